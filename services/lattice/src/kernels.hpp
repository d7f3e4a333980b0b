#pragma once
// The kernel levels' tags (docs/portability.md): Network's step kernels are member templates
// of a tag, one instantiation per level, each compiled in its own file with its -march.
namespace binn::lattice {
namespace kernel_x86_64 { struct Tag {}; }
namespace kernel_v3 { struct Tag {}; }
namespace kernel_v4 { struct Tag {}; }
}  // namespace binn::lattice
