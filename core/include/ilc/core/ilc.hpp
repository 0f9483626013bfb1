// Umbrella header for core/.
#pragma once

#include "ilc/core/bound_pattern.hpp"
#include "ilc/core/broyden_controller.hpp"
#include "ilc/core/constant_kernel.hpp"
#include "ilc/core/deadzone.hpp"
#include "ilc/core/first_order_kernel.hpp"
#include "ilc/core/gaussian_rbf_basis.hpp"
#include "ilc/core/ilc_algorithm.hpp"
#include "ilc/core/ilc_controller.hpp"
#include "ilc/core/ilc_data.hpp"
#include "ilc/core/ilc_model.hpp"
#include "ilc/core/jacobian_prior.hpp"
#include "ilc/core/learned_state_codec.hpp"
#include "ilc/core/magnitude_limit.hpp"
#include "ilc/core/taylor_basis.hpp"
#include "ilc/core/visual_servo.hpp"
