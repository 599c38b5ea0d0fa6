# auvgrav::drift — drift error model of the triax and the joint drift + thermal calibration fit
# (Ceres, PRIVATE: no Ceres header appears in a public header). Depends on models and thermal.
auvgrav_add_module(drift
  SOURCES
    src/calibration.cpp
    src/horizontal_bias.cpp
  PUBLIC_DEPS auvgrav::models auvgrav::thermal
  PRIVATE_DEPS Ceres::ceres)
