// Compiled as code linking vs_results: the sweep is above results, so this include must fail.
#include "sweep/sweep.h"
