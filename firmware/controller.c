/* The controller alone, in its own translation unit: the generated header's
 * implementation and nothing else.  Keeping it apart from main.c lets
 * `arm-none-eabi-size controller.o` report the controller's own flash and
 * RAM footprint (`make size`). */
#define HUMANOID_IMPLEMENTATION
#include "humanoid.h"
