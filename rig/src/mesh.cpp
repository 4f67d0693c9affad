#include "rig/mesh.h"
