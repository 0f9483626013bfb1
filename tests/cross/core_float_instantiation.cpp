// Explicit float instantiations of every controller configuration core/ offers, compiled for
// the bare-metal Cortex-M4F target by cross_core_headers_cortex_m4: every member function is
// instantiated (not only those a particular program calls), so a construct that does not build
// for arm-none-eabi (no exceptions, no RTTI, 32-bit size_t/int, single-precision FPU) or that
// references the heap shows up here. The test also runs nm on this object.
#include "ilc/core/ilc.hpp"

namespace ilc {

// The paper's visual-servoing configuration (n = 8, m = 6, L = 9, K = 251), with bounds on
// every element and with the Jacobian bound pattern (vs::IlcNn), and its model / data split:
// the model, the data, the algorithms on them and IlcTrainer.
template class IlcController<float, 8, 6, 251, TaylorBasis<float, 8>, ConstantKernel<float>>;
template class IlcController<float, 8, 6, 251, TaylorBasis<float, 8>, ConstantKernel<float>,
                             JacobianTermBounded<8, 6, 9>>;
template class IlcModel<float, 8, 6, 251, TaylorBasis<float, 8>, ConstantKernel<float>, JacobianTermBounded<8, 6, 9>>;
template class IlcData<vs::IlcNnModel<float>>;
template struct IlcAlgorithm<vs::IlcNnModel<float>>;
template class IlcTrainer<vs::IlcNnModel<float>>;
// First-order kernel (one state scalar per element), also with compact bounds.
template class IlcController<float, 8, 6, 32, TaylorBasis<float, 8>, FirstOrderKernel<float>>;
template class IlcController<float, 8, 6, 32, TaylorBasis<float, 8>, FirstOrderKernel<float>,
                             JacobianTermBounded<8, 6, 9>>;
// Gaussian RBF basis and a wide input matrix (n < m: the other branch of the least-norm solver).
template class IlcController<float, 2, 3, 16, GaussianRbfBasis<float, 2, 4>, ConstantKernel<float>>;
template class IlcController<float, 2, 3, 16, GaussianRbfBasis<float, 2, 4, false>, FirstOrderKernel<float>>;
// The dynamic-Broyden baseline.
template class BroydenController<float, 8, 6, 251>;
// Two static cameras (vs::two_camera, 96 bounded Jacobian weights): not in the firmware images,
// but every member builds for the target too: IlcNn, the constant basis (L = 1, 356 kB in
// float), and IlcNnTaylor, the first-order basis (L = 17, 2.16 MB).
template class IlcController<float, 16, 6, 251, TaylorBasis<float, 16, 0>, ConstantKernel<float>,
                             JacobianTermBounded<16, 6, 1>>;
template class IlcController<float, 16, 6, 251, TaylorBasis<float, 16>, ConstantKernel<float>,
                             JacobianTermBounded<16, 6, 17>>;
// One camera with the constant basis (vs::IlcNnConstantBasis, L = 1).
template class IlcController<float, 8, 6, 251, TaylorBasis<float, 8, 0>, ConstantKernel<float>,
                             JacobianTermBounded<8, 6, 1>>;
template class BroydenController<float, 16, 6, 251>;

}  // namespace ilc
