# auvgrav::tumble — multi-position (tumble) calibration of the triax: bias, scale, non-orthogonality,
# per-axis thermal and drift (Ceres, PRIVATE). The pure model is models/triax_alignment.hpp.
auvgrav_add_module(tumble
  SOURCES
    src/tumble_fit.cpp
  PUBLIC_DEPS auvgrav::models
  PRIVATE_DEPS Ceres::ceres)
