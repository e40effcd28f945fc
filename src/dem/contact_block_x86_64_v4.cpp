// The block contact kernel compiled for x86-64-v4 (AVX-512, 8 lanes per instruction) in a portable x86-64 build;
// contact_block.cpp runs it where the processor has the instructions (CMakeLists.txt gives this
// file -march=x86-64-v4 -ffp-contract=off: no fused multiply-add, the same bits as the baseline).
#ifdef TUMBLER_BLOCK_DISPATCH
#include "contact_block_lanes.hpp"

namespace tumbler::dem {

extern const BlockKernels block_kernels_x86_64_v4;
const BlockKernels        block_kernels_x86_64_v4 = TUMBLER_BLOCK_KERNELS;

} // namespace tumbler::dem
#endif
