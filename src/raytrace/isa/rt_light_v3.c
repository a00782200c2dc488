/* rt_light.c compiled for x86-64-v3 (rt_v3.h). */
#include "rt_v3.h"
#include "../rt_light.c"
