# auvgrav::scenarios — the synthetic-mission simulator. Depends on models only (never on the engine).
auvgrav_add_module(scenarios SOURCES src/plan.cpp src/profile.cpp src/simulator.cpp src/threaded_sink.cpp
  PUBLIC_DEPS auvgrav::models PRIVATE_DEPS GeographicLib::GeographicLib)
