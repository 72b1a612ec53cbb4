//! The 128x64 4-bit grey OLED of the Stellaris LM3S6965 evaluation board
//! (an SSD0323 controller on SSI0), as QEMU's `lm3s6965evb` machine emulates
//! it, behind embedded-graphics' [`DrawTarget`].
//!
//! # What QEMU models (`hw/display/ssd0323.c`, `hw/arm/stellaris.c`)
//!
//! - SSI0 is a PL022 at `0x4000_8000` (`hw/ssi/pl022.c`). A write to its data
//!   register moves the frame to the controller at once (no line speed), but
//!   only while the port is enabled (CR1.SSE), only with the frame size set
//!   in CR0.DSS (the reset mask is zero bits), and only while the receive
//!   FIFO has room: a driver that never reads the data register back stalls
//!   after 8 frames. Clock rate, prescaler and frame format are ignored.
//! - GPIO port C pin 7 (`0x4000_6000`) is the controller's data/command
//!   input: low, bytes are commands; high, bytes go to display RAM.
//! - GPIO port D pin 0 (`0x4000_7000`) is split to two chip selects: the SD
//!   card's (active low) and the OLED's (active high in the model). The
//!   machine raises it at reset, so the OLED is selected; this driver drives
//!   it high as an output, which keeps that state and, on the real board
//!   (where D0 is the SD card's active-low select), deselects the card.
//! - Display RAM is 64 bytes per row, two pixels per byte, the **high
//!   nibble the left (even x) pixel**. Commands `0x15 a b` and `0x75 a b` set
//!   the column (byte, 0..=63) and row (0..=79; the screen shows 0..=63)
//!   windows; data bytes fill the window left to right, top to bottom, and
//!   wrap to its start. Only bit 2 of the remap command (vertical address
//!   increment) is modelled; contrast, current, timing, grey-scale table and
//!   display on/off are accepted and ignored.
//! - The screen (`screendump`) is 512x256, each pixel a 4x4 block of the
//!   grey `17 * level` in R, G and B (`(level << 4) | level`).
//!
//! # What real hardware needs in addition
//!
//! QEMU gates no clocks, ignores pad settings and needs no delays;
//! [`Oled::new`] still does what the real board needs where it is a register
//! write, following the board vendor's driver for this panel (StellarisWare's
//! `osram128x64x4.c`):
//! - Clock gating: RCGC1 (`0x400F_E104`) bit 4 for SSI0 and RCGC2
//!   (`0x400F_E108`) bits 0, 2, 3 for GPIO ports A, C, D, then a few cycles
//!   before the first access to those peripherals (done here by reading
//!   RCGC2 back).
//! - Pins: PA2 (clock), PA3 (frame select, the OLED's chip select on the
//!   board) and PA5 (transmit) given to the SSI by GPIOAFSEL (`0x4000_4420`),
//!   with 8 mA drive (GPIODR8R, `0x4000_4508`), weak pull-ups (GPIOPUR,
//!   `0x4000_4510`) and digital enable (GPIODEN, `0x4000_451C`); PC7 and PD0
//!   outputs with digital enable (`0x4000_651C`, `0x4000_751C`).
//! - SSI clock: CPSR (`0x4000_8010`) = 12 and CR0.SCR = 0 give 1 MHz from the
//!   12 MHz (+-30 %) internal oscillator the chip runs on after reset; a
//!   firmware that raises the system clock with the PLL must raise the
//!   prescaler with it. CR0 selects SPI mode 2 (SPO = 1, SPH = 0), as the
//!   vendor's driver does.
//! - The controller's set-up: the vendor's list (contrast, current range,
//!   re-map, start line, display offset, multiplex ratio, phase length, row
//!   period, clock divide, VSL, VCOMH, VP, grey-scale table, DC-DC converter
//!   on) is sent before display on; QEMU accepts and ignores all but the
//!   re-map.
//! - Reset timing: QEMU's controller takes commands at once. The vendor's
//!   driver does no reset pulse or wait of its own before its list, so this
//!   driver does none either; a board that gives the controller's reset line
//!   to a GPIO must pulse it and wait the time the SSD0323 datasheet gives
//!   before the first command.
//! - Before changing the data/command line the driver waits until the SSI is
//!   idle (SR.BSY clear), so the last byte of a command is not taken as data;
//!   under QEMU the port is idle after every write.

use core::convert::Infallible;
use core::ptr::{read_volatile, write_volatile};

use embedded_graphics_core::draw_target::DrawTarget;
use embedded_graphics_core::geometry::{Dimensions, OriginDimensions, Size};
use embedded_graphics_core::pixelcolor::{Gray4, GrayColor};
use embedded_graphics_core::primitives::{PointsIter, Rectangle};
use embedded_graphics_core::Pixel;

/// Width of the screen in pixels.
const WIDTH: usize = 128;
/// Height of the screen in pixels (the controller has 80 rows of RAM; the
/// panel and QEMU show the first 64).
const HEIGHT: usize = 64;
/// Bytes of display RAM per row: two 4-bit pixels per byte.
const ROW_BYTES: usize = WIDTH / 2;
/// Bytes of the whole screen.
const SCREEN_BYTES: usize = ROW_BYTES * HEIGHT;

/// System control: run-mode clock gating of SSI0 (bit 4).
const SYSCTL_RCGC1: usize = 0x400F_E104;
/// System control: run-mode clock gating of the GPIO ports (bit n = port n).
const SYSCTL_RCGC2: usize = 0x400F_E108;
/// RCGC1: SSI0.
const RCGC1_SSI0: u32 = 1 << 4;
/// RCGC2: GPIO ports A, C, D.
const RCGC2_GPIO_ACD: u32 = (1 << 0) | (1 << 2) | (1 << 3);

/// GPIO port A: the SSI0 pins PA2..PA5.
const GPIO_A: usize = 0x4000_4000;
/// GPIO port C: PC7 is the controller's data/command input.
const GPIO_C: usize = 0x4000_6000;
/// GPIO port D: PD0 is the chip-select line QEMU splits to SD card and OLED.
const GPIO_D: usize = 0x4000_7000;
/// GPIO direction register (1 = output).
const GPIO_DIR: usize = 0x400;
/// GPIO alternate function select (1 = pin driven by its peripheral).
const GPIO_AFSEL: usize = 0x420;
/// GPIO 8 mA drive select.
const GPIO_DR8R: usize = 0x508;
/// GPIO pull-up select.
const GPIO_PUR: usize = 0x510;
/// GPIO digital enable.
const GPIO_DEN: usize = 0x51C;
/// The data/command pin, PC7.
const PIN_DC: u32 = 1 << 7;
/// The chip-select pin, PD0.
const PIN_CS: u32 = 1 << 0;
/// The SSI0 pins the display uses: PA2 (clock), PA3 (frame select), PA5
/// (transmit).
const PINS_SSI0: u32 = (1 << 2) | (1 << 3) | (1 << 5);

/// SSI0, an ARM PL022.
const SSI0: usize = 0x4000_8000;
/// Control 0: serial clock rate, phase, polarity, frame format, data size.
const SSI_CR0: usize = 0x00;
/// Control 1: enable (bit 1), master/slave (bit 2).
const SSI_CR1: usize = 0x04;
/// Data: write to transmit, read to drain the receive FIFO.
const SSI_DR: usize = 0x08;
/// Status: TNF (bit 1), RNE (bit 2), BSY (bit 4).
const SSI_SR: usize = 0x0C;
/// Clock prescale divisor (even, 2..=254).
const SSI_CPSR: usize = 0x10;
/// CR0: 8-bit frames (DSS = 7), Freescale SPI (FRF = 0), SPO = 1, SPH = 0
/// (mode 2), SCR = 0.
const CR0_8BIT_MODE2: u32 = 0x07 | (1 << 6);
/// CR1: port enabled, master.
const CR1_ENABLE: u32 = 1 << 1;
/// CPSR: 12 MHz / 12 = 1 MHz serial clock after reset (see the module docs).
const CPSR_1MHZ: u32 = 12;
/// SR: transmit FIFO not full.
const SR_TNF: u32 = 1 << 1;
/// SR: receive FIFO not empty.
const SR_RNE: u32 = 1 << 2;
/// SR: busy (transmitting, or transmit FIFO not empty).
const SR_BSY: u32 = 1 << 4;

/// SSD0323 command: set column address window (two arguments, in bytes).
const CMD_COLUMNS: u8 = 0x15;
/// SSD0323 command: set row address window (two arguments).
const CMD_ROWS: u8 = 0x75;
/// The SSD0323 set-up of the board vendor's driver (from OSRAM's application
/// note AN018 for this panel), each command with its arguments.
///
/// The re-map `0x52`: COM split odd/even (bit 6), COM re-map (bit 4), nibble
/// re-map (bit 1: the high nibble is the left pixel, as QEMU always shows
/// it), horizontal address increment (bit 2 clear: the only bit QEMU models).
const SETUP: &[&[u8]] = &[
    &[0x81, 50],                                             // contrast
    &[0x85],                                                 // half current range
    &[0xA0, 0x52],                                           // re-map (see above)
    &[0xA1, 0],                                              // display start line
    &[0xA2, 0x4C],                                           // display offset
    &[0xA4],                                                 // normal display
    &[0xA8, 63],                                             // multiplex ratio: 64 rows
    &[0xB1, 0x22],                                           // phase length
    &[0xB2, 70],                                             // row period
    &[0xB3, 0xF1],                                           // display clock divide
    &[0xBF, 0x0D],                                           // VSL
    &[0xBE, 0x02],                                           // VCOMH
    &[0xBC, 0x10],                                           // VP
    &[0xB8, 0x01, 0x11, 0x22, 0x32, 0x43, 0x54, 0x65, 0x76], // grey-scale table
    &[0xAD, 0x03],                                           // DC-DC converter on
];
/// SSD0323 command: display on.
const CMD_DISPLAY_ON: u8 = 0xAF;

/// Reads the 32-bit register at `addr`.
fn read_reg(addr: usize) -> u32 {
    // SAFETY: every caller passes one of the register addresses above, an
    // aligned, always-mapped peripheral register of the LM3S6965 whose read
    // has no side effect on memory the program owns.
    unsafe { read_volatile(addr as *const u32) }
}

/// Writes `value` to the 32-bit register at `addr`.
fn write_reg(addr: usize, value: u32) {
    // SAFETY: as in `read_reg`; the writes configure the system control,
    // GPIO and SSI peripherals only, never memory the program owns.
    unsafe { write_volatile(addr as *mut u32, value) }
}

/// Sets the bits `bits` of the register at `addr`, keeping the others.
fn set_bits(addr: usize, bits: u32) {
    write_reg(addr, read_reg(addr) | bits);
}

/// Writes `value` to the pins `pins` of the GPIO port at `port`: the data
/// register's address bits 9..2 mask the pins a write changes.
fn write_pins(port: usize, pins: u32, value: u32) {
    // `pins` is 8 bits, so the offset is below 0x400, inside the data window.
    write_reg(port + ((pins as usize & 0xFF) << 2), value);
}

/// Reads and discards what the SSI received, so the transmitter never stalls
/// on a full receive FIFO (QEMU's PL022 stops transmitting then).
fn drain_rx() {
    while read_reg(SSI0 + SSI_SR) & SR_RNE != 0 {
        let _ = read_reg(SSI0 + SSI_DR);
    }
}

/// Waits until the SSI has sent everything, draining what it receives.
fn wait_idle() {
    while read_reg(SSI0 + SSI_SR) & SR_BSY != 0 {
        drain_rx();
    }
    drain_rx();
}

/// Sends one byte over SSI0.
fn send(byte: u8) {
    while read_reg(SSI0 + SSI_SR) & SR_TNF == 0 {
        drain_rx();
    }
    write_reg(SSI0 + SSI_DR, u32::from(byte));
    drain_rx();
}

/// Switches the controller between commands (`false`) and display data
/// (`true`), once the bytes sent in the other mode are out.
fn data_mode(data: bool) {
    wait_idle();
    write_pins(GPIO_C, PIN_DC, if data { PIN_DC } else { 0 });
}

/// Sends `bytes` as commands, then returns the controller to data mode.
fn command(bytes: &[u8]) {
    data_mode(false);
    for &b in bytes {
        send(b);
    }
    data_mode(true);
}

/// Sets the controller's address window to the bytes `col0..=col1` (two
/// pixels each) of the rows `row0..=row1`; data then fills it row by row.
fn set_window(col0: u8, col1: u8, row0: u8, row1: u8) {
    command(&[CMD_COLUMNS, col0, col1, CMD_ROWS, row0, row1]);
}

/// The smallest rectangle of screen pixels that `draw_iter` changed, in
/// inclusive pixel coordinates, each inside the screen.
#[derive(Clone, Copy)]
struct Dirty {
    x0: usize,
    y0: usize,
    x1: usize,
    y1: usize,
}

/// The board's OLED: the SSI0 link to its SSD0323 and a shadow of the
/// display RAM.
///
/// Owns SSI0 and the pins PA2, PA3, PA5, PC7 and PD0; create one only.
/// [`fill_contiguous`](DrawTarget::fill_contiguous) of an area with even `x`
/// and even width inside the screen streams two pixels per byte into an
/// address window of that area; every other drawing changes the shadow and
/// then sends the bytes of the smallest window holding the change, so a
/// single pixel keeps its neighbour in the same byte.
pub struct Oled {
    /// The display RAM as last sent: row-major, 64 bytes per row, the high
    /// nibble the left pixel.
    shadow: [u8; SCREEN_BYTES],
}

// `Default` would hide that creating an `Oled` takes over the hardware.
#[allow(clippy::new_without_default)]
impl Oled {
    /// Enables and configures GPIO ports A, C, D and SSI0, selects the OLED,
    /// sends the controller's set-up, clears the screen to black (level 0)
    /// and switches the display on.
    pub fn new() -> Oled {
        set_bits(SYSCTL_RCGC1, RCGC1_SSI0);
        set_bits(SYSCTL_RCGC2, RCGC2_GPIO_ACD);
        // A read-back gives the clock gates the cycles they need before the
        // peripherals answer (real chip only).
        let _ = read_reg(SYSCTL_RCGC2);

        set_bits(GPIO_A + GPIO_AFSEL, PINS_SSI0);
        set_bits(GPIO_A + GPIO_DR8R, PINS_SSI0);
        set_bits(GPIO_A + GPIO_PUR, PINS_SSI0);
        set_bits(GPIO_A + GPIO_DEN, PINS_SSI0);
        // Data/command: an output, low (command) until the first data.
        set_bits(GPIO_C + GPIO_DEN, PIN_DC);
        set_bits(GPIO_C + GPIO_DIR, PIN_DC);
        write_pins(GPIO_C, PIN_DC, 0);
        // PD0: QEMU's pins only take data writes as outputs, so it becomes
        // an output (briefly low) before it is driven high.
        set_bits(GPIO_D + GPIO_DEN, PIN_CS);
        set_bits(GPIO_D + GPIO_DIR, PIN_CS);
        write_pins(GPIO_D, PIN_CS, PIN_CS);

        write_reg(SSI0 + SSI_CR1, 0);
        write_reg(SSI0 + SSI_CR0, CR0_8BIT_MODE2);
        write_reg(SSI0 + SSI_CPSR, CPSR_1MHZ);
        write_reg(SSI0 + SSI_CR1, CR1_ENABLE);
        drain_rx();

        data_mode(false);
        for &b in SETUP.iter().flat_map(|cmd| cmd.iter()) {
            send(b);
        }
        // The controller's RAM holds anything after power-up (zeros in
        // QEMU); clearing it makes the shadow true.
        let oled = Oled {
            shadow: [0; SCREEN_BYTES],
        };
        oled.send_window(0, WIDTH - 1, 0, HEIGHT - 1);
        command(&[CMD_DISPLAY_ON]);
        oled
    }

    /// Sends the shadow's bytes holding pixels `x0..=x1` of rows `y0..=y1`
    /// (inclusive, inside the screen) through one address window.
    fn send_window(&self, x0: usize, x1: usize, y0: usize, y1: usize) {
        let (c0, c1) = (x0 / 2, x1 / 2);
        // Columns are below 64 and rows below 64, so they fit in a byte.
        set_window(c0 as u8, c1 as u8, y0 as u8, y1 as u8);
        for row in self.shadow.chunks_exact(ROW_BYTES).take(y1 + 1).skip(y0) {
            for &b in row.iter().take(c1 + 1).skip(c0) {
                send(b);
            }
        }
    }

    /// The screen pixels `(x, y)`, `(x + width - 1, y + height - 1)` of
    /// `area` when the fast path can stream it: non-empty, inside the
    /// screen, with even `x` and even width.
    fn stream_window(area: &Rectangle) -> Option<(usize, usize, usize, usize)> {
        let x = usize::try_from(area.top_left.x).ok()?;
        let y = usize::try_from(area.top_left.y).ok()?;
        let w = usize::try_from(area.size.width).ok()?;
        let h = usize::try_from(area.size.height).ok()?;
        let fits = w > 0
            && h > 0
            && x % 2 == 0
            && w % 2 == 0
            && x.checked_add(w)? <= WIDTH
            && y.checked_add(h)? <= HEIGHT;
        fits.then(|| (x, x + w - 1, y, y + h - 1))
    }
}

impl OriginDimensions for Oled {
    fn size(&self) -> Size {
        Size::new(WIDTH as u32, HEIGHT as u32)
    }
}

impl DrawTarget for Oled {
    type Color = Gray4;
    type Error = Infallible;

    /// Changes the shadow for every pixel inside the screen (others are
    /// skipped), then sends the smallest window holding the changes.
    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Pixel<Self::Color>>,
    {
        let mut dirty: Option<Dirty> = None;
        for Pixel(p, color) in pixels {
            let (Ok(x), Ok(y)) = (usize::try_from(p.x), usize::try_from(p.y)) else {
                continue;
            };
            if x >= WIDTH || y >= HEIGHT {
                continue;
            }
            let Some(byte) = self.shadow.get_mut(y * ROW_BYTES + x / 2) else {
                continue;
            };
            let level = color.luma() & 0x0F;
            *byte = if x % 2 == 0 {
                (level << 4) | (*byte & 0x0F)
            } else {
                (*byte & 0xF0) | level
            };
            dirty = Some(match dirty {
                None => Dirty {
                    x0: x,
                    y0: y,
                    x1: x,
                    y1: y,
                },
                Some(d) => Dirty {
                    x0: d.x0.min(x),
                    y0: d.y0.min(y),
                    x1: d.x1.max(x),
                    y1: d.y1.max(y),
                },
            });
        }
        if let Some(d) = dirty {
            self.send_window(d.x0, d.x1, d.y0, d.y1);
        }
        Ok(())
    }

    /// Streams `colors` two pixels per byte into an address window of
    /// `area` when `area` lies inside the screen with even `x` and even
    /// width; otherwise clips `area` to the screen and draws through the
    /// shadow. Stops early, without error, when `colors` ends early.
    fn fill_contiguous<I>(&mut self, area: &Rectangle, colors: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = Self::Color>,
    {
        let Some((x0, x1, y0, y1)) = Self::stream_window(area) else {
            if area.intersection(&self.bounding_box()).size == Size::zero() {
                return Ok(());
            }
            return self.draw_iter(area.points().zip(colors).map(|(p, color)| Pixel(p, color)));
        };
        let (c0, c1) = (x0 / 2, x1 / 2);
        set_window(c0 as u8, c1 as u8, y0 as u8, y1 as u8);
        let mut colors = colors.into_iter();
        for row in self
            .shadow
            .chunks_exact_mut(ROW_BYTES)
            .take(y1 + 1)
            .skip(y0)
        {
            for byte in row.iter_mut().take(c1 + 1).skip(c0) {
                let Some(left) = colors.next() else {
                    return Ok(());
                };
                let right = colors.next();
                let low = right.map_or(*byte & 0x0F, |c| c.luma() & 0x0F);
                *byte = ((left.luma() & 0x0F) << 4) | low;
                send(*byte);
                if right.is_none() {
                    return Ok(());
                }
            }
        }
        Ok(())
    }
}
