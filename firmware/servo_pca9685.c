/* The servo driver of servo.h: two PCA9685 boards on the AVR's TWI (I2C master, 400 kHz, polled).
 * Nothing here is particular to one AVR: the TWI registers and <util/twi.h>'s status codes are the
 * same on the ATmega328P and the ATmega2560.  tests/test_servos.py runs the firmware under simavr
 * with two emulated PCA9685s (firmware/servo_sim.c) and checks every joint's pulse. */
#include "servo.h"

#include <avr/io.h>
#include <util/delay.h>
#include <util/twi.h>

/* the PCA9685's registers (NXP PCA9685 datasheet rev. 4, section 7.3) */
#define PCA9685_MODE1 0x00u
#define PCA9685_MODE2 0x01u
#define PCA9685_LED0_ON_L 0x06u /* then ON_H, OFF_L, OFF_H; channel n at 0x06 + 4n */
#define PCA9685_PRE_SCALE 0xFEu
#define MODE1_AI 0x20u          /* register auto-increment: one write sets a channel's 4 registers */
#define MODE1_SLEEP 0x10u       /* the oscillator off; PRE_SCALE can be written only then */
#define MODE1_ALLCALL 0x01u     /* the power-up default, kept */
#define MODE2_OUTDRV 0x04u      /* totem-pole outputs, what a servo's signal line wants */
#define PCA9685_BASE 0x40u      /* the address of a board with no address jumper set */
#define PCA9685_CHANNELS 16

#define PCA9685_OSC_HZ 25000000ul /* the internal oscillator */
#define SERVO_HZ 50ul
/* PRE_SCALE = round(osc / (4096 x rate)) - 1 (datasheet equation 1): 121 for 50 Hz */
#define SERVO_PRESCALE ((PCA9685_OSC_HZ + 2048ul * SERVO_HZ) / (4096ul * SERVO_HZ) - 1ul)

#define BOARDS ((HUMANOID_OUTPUT_COUNT + PCA9685_CHANNELS - 1) / PCA9685_CHANNELS)
#define I2C_HZ 400000ul
/* SCL = F_CPU / (16 + 2 TWBR) with the prescaler at 1; the datasheet wants TWBR >= 10 */
#define TWI_BITRATE ((F_CPU / I2C_HZ - 16ul) / 2ul)
/* how long to wait for the bus before calling a board absent: about 1 ms, some 40 byte times */
#define TWI_POLLS ((uint16_t)(F_CPU / 8000ul))

typedef char servo_bitrate_in_range[(TWI_BITRATE >= 10ul && TWI_BITRATE <= 255ul) ? 1 : -1];
typedef char servo_boards_fit_the_mask[(BOARDS <= 8) ? 1 : -1];

/* each joint's range of motion, raw (the header's _MIN and _MAX), indexed by output */
typedef struct {
    int32_t low, high;
} servo_range;

#define JOINT(x) [HUMANOID_OUT_##x] = {(int32_t)HUMANOID_OUT_##x##_MIN, (int32_t)HUMANOID_OUT_##x##_MAX}
static const servo_range ranges[] PNC_ROM = {
    JOINT(HN_dot_alpha), JOINT(HN_dot_beta), JOINT(HN_dot_gamma),
    JOINT(LA_dot_alpha), JOINT(LA_dot_beta), JOINT(LA_dot_gamma),
    JOINT(RA_dot_alpha), JOINT(RA_dot_beta), JOINT(RA_dot_gamma),
    JOINT(LF_dot_gamma), JOINT(RF_dot_gamma),
    JOINT(TR_dot_alpha), JOINT(TR_dot_beta), JOINT(TR_dot_gamma),
    JOINT(LT_dot_alpha), JOINT(LT_dot_beta), JOINT(LT_dot_gamma),
    JOINT(RT_dot_alpha), JOINT(RT_dot_beta), JOINT(RT_dot_gamma),
    JOINT(LL_dot_gamma), JOINT(RL_dot_gamma),
};
/* a model with other outputs needs another table: the build says so */
typedef char servo_one_range_per_output[(sizeof ranges / sizeof ranges[0] == HUMANOID_OUTPUT_COUNT) ? 1 : -1];

static uint8_t marked[(HUMANOID_OUTPUT_COUNT + 7) / 8];
static uint8_t present; /* bit b: the board at PCA9685_BASE + b */

uint16_t servo_count(int64_t raw, int64_t low, int64_t high)
{
    uint32_t span = (uint32_t)(high - low);
    uint32_t from_low = raw <= low ? 0u : raw >= high ? span : (uint32_t)(raw - low);
    /* where raw is in the range, in 4096ths (32-bit: a span below 2^20 raw units, 1 048 degrees) */
    uint32_t share = span == 0u ? 0u : (from_low * 4096u + span / 2u) / span;
    uint32_t micros_4096 = (uint32_t)SERVO_MIN_US * 4096u + share * (uint32_t)(SERVO_MAX_US - SERVO_MIN_US);
    /* counts = us x (osc in MHz) / (PRE_SCALE + 1) */
    uint32_t per_count = 4096u * (uint32_t)(SERVO_PRESCALE + 1ul);
    return (uint16_t)((micros_4096 * (uint32_t)(PCA9685_OSC_HZ / 1000000ul) + per_count / 2u) / per_count);
}

/* the status after the operation TWCR starts, or 0 if the bus never answered */
static uint8_t twi_do(uint8_t control)
{
    uint16_t polls = TWI_POLLS;
    TWCR = (uint8_t)(control | _BV(TWINT) | _BV(TWEN));
    while ((TWCR & _BV(TWINT)) == 0u) {
        if (--polls == 0u) {
            return 0u;
        }
    }
    return (uint8_t)TW_STATUS;
}

/* The board took the byte (the address or a data byte).  Like Arduino's Wire (twi.c), either
 * acknowledgement status is taken for the address: simavr 1.6 reports TW_MT_DATA_ACK there. */
static uint8_t acked(uint8_t status)
{
    return status == TW_MT_SLA_ACK || status == TW_MT_DATA_ACK;
}

static void twi_stop(void)
{
    uint16_t polls = TWI_POLLS;
    TWCR = (uint8_t)(_BV(TWINT) | _BV(TWEN) | _BV(TWSTO));
    while ((TWCR & _BV(TWSTO)) != 0u && --polls != 0u) {
    }
}

static uint8_t twi_send(uint8_t byte)
{
    TWDR = byte;
    return twi_do(0u);
}

/* One write transaction: the register, then `count` bytes into it and the next ones (MODE1_AI).
 * 1 if the board took every byte; a board that did not is absent from then on. */
static uint8_t board_write(uint8_t board, uint8_t reg, const uint8_t *bytes, uint8_t count)
{
    uint8_t ok = (present & (1u << board)) != 0u && twi_do(_BV(TWSTA)) == TW_START
                 && acked(twi_send((uint8_t)((PCA9685_BASE + board) << 1) | TW_WRITE))
                 && twi_send(reg) == TW_MT_DATA_ACK;
    for (uint8_t i = 0; ok && i < count; i++) {
        ok = twi_send(bytes[i]) == TW_MT_DATA_ACK;
    }
    twi_stop();
    if (!ok) {
        present = (uint8_t)(present & ~(1u << board));
    }
    return ok;
}

static void board_set(uint8_t board, uint8_t reg, uint8_t value)
{
    (void)board_write(board, reg, &value, 1u);
}

/* the joint's pulse: on at count 0 of each period, off at its count */
static void send_joint(const humanoid_state *s, int output)
{
    servo_range range;
    uint8_t channel = (uint8_t)(output % PCA9685_CHANNELS);
    pnc_rom_copy(&range, &ranges[output], (unsigned)sizeof range);
    uint16_t off = servo_count(humanoid_output(s, output), range.low, range.high);
    uint8_t led[4] = {0u, 0u, (uint8_t)(off & 0xFFu), (uint8_t)(off >> 8)};
    (void)board_write((uint8_t)(output / PCA9685_CHANNELS), (uint8_t)(PCA9685_LED0_ON_L + 4u * channel), led, 4u);
}

void servo_mark(int output)
{
    if (output >= 0 && output < HUMANOID_OUTPUT_COUNT) {
        marked[output / 8] = (uint8_t)(marked[output / 8] | (1u << (output % 8)));
    }
}

void servo_flush(const humanoid_state *s)
{
    for (int output = 0; output < HUMANOID_OUTPUT_COUNT; output++) {
        uint8_t bit = (uint8_t)(1u << (output % 8));
        if ((marked[output / 8] & bit) != 0u) {
            marked[output / 8] = (uint8_t)(marked[output / 8] & ~bit);
            send_joint(s, output);
        }
    }
}

void servo_start(const humanoid_state *s)
{
    TWSR = 0u; /* prescaler 1 */
    TWBR = (uint8_t)TWI_BITRATE;
    present = (uint8_t)((1u << BOARDS) - 1u);
    for (uint8_t board = 0; board < BOARDS; board++) {
        /* asleep, so PRE_SCALE takes; the channels are set before the outputs start */
        board_set(board, PCA9685_MODE1, MODE1_SLEEP | MODE1_AI | MODE1_ALLCALL);
        board_set(board, PCA9685_PRE_SCALE, (uint8_t)SERVO_PRESCALE);
        board_set(board, PCA9685_MODE2, MODE2_OUTDRV);
    }
    for (int output = 0; output < HUMANOID_OUTPUT_COUNT; output++) {
        send_joint(s, output);
    }
    for (uint8_t board = 0; board < BOARDS; board++) {
        board_set(board, PCA9685_MODE1, MODE1_AI | MODE1_ALLCALL);
    }
    _delay_us(500); /* the oscillator's start-up (datasheet 7.3.1.1) */
}

unsigned servo_boards(void)
{
    return present;
}
