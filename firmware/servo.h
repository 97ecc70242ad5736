/* Hobby servos for the humanoid's 22 joints, on an AVR (ATmega328P or ATmega2560: both have the
 * TWI and are clocked at F_CPU): two PCA9685 16-channel PWM boards on the I2C bus, as 22-servo hobby
 * humanoids are wired.  servo_pca9685.c; docs/firmware.md, "Servos".
 *
 *   wiring   output n (HUMANOID_OUT_x, the header's numbering) on channel n % 16 of the board at
 *            I2C address 0x40 + n / 16: HN.alpha .. LT.beta on 0x40, LT.gamma .. RL.gamma on 0x41
 *   signal   50 Hz (PRE_SCALE 121: 25 MHz / (4096 x 122) = 50.03 Hz, one count 4.88 us), each
 *            joint's range of motion (its output's declared range) mapped linearly onto
 *            SERVO_MIN_US .. SERVO_MAX_US
 *
 * The controller calls HUMANOID_ON_OUTPUT from inside humanoid_tick after every event that moved a
 * joint; the hook only marks the joint (one bit), so the work per tick stays the controller's.
 * servo_flush, after each tick in the main loop, sends the marked joints' pulses over I2C. */
#ifndef FIRMWARE_SERVO_H
#define FIRMWARE_SERVO_H

/* The hook's half: joint `output` has a new set-point (read back at the flush).  O(1).  Defined
 * before the header, whose implementation (controller.c) expands HUMANOID_ON_OUTPUT. */
void servo_mark(int output);
#define HUMANOID_ON_OUTPUT(s, output, raw) ((void)(s), (void)(raw), servo_mark(output))

#include "humanoid.h"

/* The pulse at each end of a joint's range.  500 .. 2500 us is the travel that digital hobby servos
 * (and 270-degree ones, for the 210-degree shoulders of Table I) take; spreading the range over it
 * gives 410 counts, 0.34 to 0.51 degrees a count, where 1000 .. 2000 us would give 205 and a count
 * of a 210-degree joint would be 1.02 degrees.  Override both for servos with a narrower travel. */
#ifndef SERVO_MIN_US
#define SERVO_MIN_US 500u
#endif
#ifndef SERVO_MAX_US
#define SERVO_MAX_US 2500u
#endif

/* Wake both boards (50 Hz, totem-pole outputs) and send every joint its pulse for the controller's
 * current angles: call once after humanoid_init.  A board that does not answer (not fitted, or an
 * emulator without a TWI: qemu-system-avr) is left alone from then on, so the firmware runs on
 * without it; servo_boards says which did. */
void servo_start(const humanoid_state *s);

/* Send the marked joints' pulses (one 6-byte I2C write each, about 150 us at 400 kHz). */
void servo_flush(const humanoid_state *s);

/* Bit b set: the board at 0x40 + b answered servo_start and every write since. */
unsigned servo_boards(void);

/* The PCA9685 count (of 4096 per period) that holds `raw` (the output's raw value) in the joint's
 * range [low, high] (raw too).  Rounded to the nearest count: at most half a count off. */
uint16_t servo_count(int64_t raw, int64_t low, int64_t high);

#endif
