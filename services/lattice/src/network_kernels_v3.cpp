// The lattice kernels at level v3 (network_kernels.inc, docs/portability.md).
#define BINN_KERNEL_NS kernel_v3
#include "network_kernels.inc"
