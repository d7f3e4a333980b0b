// The lattice kernels at level x86_64 (network_kernels.inc, docs/portability.md).
#define BINN_KERNEL_NS kernel_x86_64
#include "network_kernels.inc"
