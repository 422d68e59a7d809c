// Compiled as code linking vs_results: its own headers and those of the modules below it.
#include "episode/episode.h"
#include "geometry/pose.h"
#include "results/tables.h"
