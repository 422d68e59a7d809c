// Compiled as code linking vs_plant: a plant moves the camera by a twist and knows no control
// law, so this include must fail.
#include "control/controller.h"
