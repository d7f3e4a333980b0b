#pragma once
/// The instruction-set level the lattice kernels run at (docs/portability.md).
///
/// binn builds for any x86-64 CPU (the x86-64 baseline: SSE2) unless configured with
/// -DBINN_NATIVE=ON. The hot kernels (the lattice step of every model, box and row kernels)
/// are compiled three times — x86-64, x86-64-v3 (AVX2, FMA, BMI2) and x86-64-v4 (AVX-512
/// F/BW/CD/DQ/VL) — and each Network picks, when it is made, the highest level this CPU
/// executes, or the lower one that the environment variable BINN_ISA names.

#include <optional>
#include <string>
#include <string_view>

namespace binn::lattice {

enum class Isa { X86_64 = 1, V3 = 3, V4 = 4 };

/// "x86-64", "x86-64-v3", "x86-64-v4".
const char* to_string(Isa isa);
/// The name, or the aliases "baseline", "avx2", "avx512"; nullopt for anything else.
std::optional<Isa> parse_isa(std::string_view name);
/// The highest level this CPU executes and this build holds kernels for (X86_64 off x86).
Isa isa_supported();
/// The level new networks use: isa_supported(), or BINN_ISA's (read once; a level above
/// isa_supported() or an unknown name throws ParameterError naming the variable), or the one
/// set_isa() chose.
Isa isa_in_use();
/// Forces a level for the networks made from now on (tests and benchmarks).
/// @throws ParameterError when this CPU cannot execute it.
void set_isa(Isa isa);
/// "PROGRAM VERSION" and a line with the kernels' level: what --version prints.
std::string version_report(const std::string& program);

}  // namespace binn::lattice
