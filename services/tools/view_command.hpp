#pragma once
/// `binn view`: a read-only web page of a running system, live over DDS (docs/view.md).
#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace binn::tools {

/// `binn view --domain N [--port P] [--bind ADDR] [--duration S] [--record FILE]`, `binn view RUN_DIR`.
void add_view_command(CLI::App& app, int* exit_code);

/// A recording that cannot be read or written (the message names the file, and the line).
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One sample of a recording: its arrival time (seconds since the recording began), topic and
/// sample (binn echo's JSON of it).
struct RecordedSample {
  double t{0};
  std::string topic;
  nlohmann::json sample;
};

/// RUN_DIR/recording.jsonl for a run folder, or the file itself. @throws RecordingError.
std::string recording_file(const std::string& path);
/// Every sample of a recording, in order. @throws RecordingError naming FILE:LINE and what was expected.
std::vector<RecordedSample> read_recording(const std::string& file);

/// The page binn view serves (plain HTML, canvas and JavaScript: nothing from a network).
const std::string& view_page();

}  // namespace binn::tools
