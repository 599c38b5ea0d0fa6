# auvgrav::models — pure physics (Eigen, GeographicLib). Depends on nothing else of ours.
auvgrav_add_module(models
  SOURCES
    src/time.cpp
    src/normal_gravity.cpp
    src/eotvos.cpp
    src/tide.cpp
    src/rotation.cpp
    src/tilt.cpp
    src/frames.cpp
    src/iir_filter.cpp
    src/prism.cpp
    src/triax_alignment.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS GeographicLib::GeographicLib)
