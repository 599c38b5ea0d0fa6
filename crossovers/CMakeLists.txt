# auvgrav::crossovers — crossover detection between gravity tracks and the least-squares adjustment of
# line biases and mission drifts (GMT x2sys conventions). Pure computation on tracks in memory: it depends
# on Eigen only (not on io/: the track readers are in io/formats, the command in io/cli).
auvgrav_add_module(crossovers
  SOURCES
    src/detect.cpp
    src/adjust.cpp
  PUBLIC_DEPS Eigen3::Eigen)
