//! `make fuzz` (or `cargo +nightly fuzz run read_bag`): any bytes as a ROS 2 bag, read,
//! resampled and mapped, give a table or an error naming the file, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| echoleg::fuzz::read_bag(data));
