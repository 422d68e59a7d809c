// Compiled as code linking vs_results: the spec is beside results, so this include must fail.
#include "spec/spec.h"
