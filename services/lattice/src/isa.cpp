#include "binn/lattice/isa.hpp"

#include <atomic>
#include <cstdlib>
#include <mutex>

#include "binn/lattice/error.hpp"

namespace binn::lattice {

const char* to_string(Isa isa) {
  switch (isa) {
    case Isa::X86_64: return "x86-64";
    case Isa::V3: return "x86-64-v3";
    case Isa::V4: return "x86-64-v4";
  }
  return "?";
}

std::optional<Isa> parse_isa(std::string_view s) {
  if (s == "x86-64" || s == "baseline") return Isa::X86_64;
  if (s == "x86-64-v3" || s == "avx2") return Isa::V3;
  if (s == "x86-64-v4" || s == "avx512") return Isa::V4;
  return std::nullopt;
}

Isa isa_supported() {
#if defined(__x86_64__) && BINN_KERNELS_X86
  static const Isa level = [] {
    __builtin_cpu_init();
    const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                    __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2") &&
                    __builtin_cpu_supports("popcnt") && __builtin_cpu_supports("sse4.2");
    const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                    __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                    __builtin_cpu_supports("avx512vl");
    return v4 ? Isa::V4 : v3 ? Isa::V3 : Isa::X86_64;
  }();
  return level;
#else
  return Isa::X86_64;
#endif
}

namespace {

std::mutex g_mutex;
bool g_chosen = false;
Isa g_isa = Isa::X86_64;

void check_supported(Isa isa, const std::string& what) {
  if (static_cast<int>(isa) > static_cast<int>(isa_supported()))
    throw ParameterError(what + ": this CPU (or build) runs kernels up to " + to_string(isa_supported()) +
                         " only; expected x86-64" +
                         (isa_supported() >= Isa::V3 ? std::string(", x86-64-v3") : std::string()) +
                         (isa_supported() >= Isa::V4 ? std::string(" or x86-64-v4") : std::string()));
}

}  // namespace

Isa isa_in_use() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!g_chosen) {
    Isa isa = isa_supported();
    if (const char* env = std::getenv("BINN_ISA"); env && *env) {
      const auto p = parse_isa(env);
      if (!p)
        throw ParameterError(std::string("BINN_ISA=") + env +
                             ": expected x86-64, x86-64-v3 or x86-64-v4 (or baseline, avx2, avx512)");
      check_supported(*p, std::string("BINN_ISA=") + env);
      isa = *p;
    }
    g_isa = isa;
    g_chosen = true;
  }
  return g_isa;
}

void set_isa(Isa isa) {
  check_supported(isa, std::string("ISA ") + to_string(isa));
  std::lock_guard<std::mutex> lock(g_mutex);
  g_isa = isa;
  g_chosen = true;
}

std::string version_report(const std::string& program) {
  std::string kernels;
  try {
    kernels = to_string(isa_in_use());
  } catch (const ParameterError& e) {
    kernels = e.what();
  }
  return program + " " + BINN_VERSION + "\nkernels: " + kernels + " (this CPU runs up to " + to_string(isa_supported()) +
         "; BINN_ISA=x86-64|x86-64-v3|x86-64-v4 chooses a lower level)";
}

}  // namespace binn::lattice
