# auvgrav::engine — the streaming pipeline. Depends on models, thermal, drift.
auvgrav_add_module(engine SOURCES src/lowpass.cpp src/error_stats.cpp src/psd.cpp
  src/config.cpp src/time_offset.cpp src/pipeline.cpp src/output_stage.cpp src/static_detector.cpp
  PUBLIC_DEPS auvgrav::models auvgrav::thermal auvgrav::drift)
