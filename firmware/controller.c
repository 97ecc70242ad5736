/* The controller alone, in its own translation unit: the generated header's
 * implementation and nothing else.  Keeping it apart from main.c lets
 * `arm-none-eabi-size controller.o` report the controller's own flash and
 * RAM footprint (`make size`).  With FIRMWARE_SERVOS (the AVR firmware),
 * servo.h comes first: its HUMANOID_ON_OUTPUT hands each joint's new
 * set-point to the servo driver (servo_pca9685.c). */
#define HUMANOID_IMPLEMENTATION
#ifdef FIRMWARE_SERVOS
#include "servo.h"
#endif
#include "humanoid.h"
