// The lattice kernels at level v4 (network_kernels.inc, docs/portability.md).
#define BINN_KERNEL_NS kernel_v4
#include "network_kernels.inc"
