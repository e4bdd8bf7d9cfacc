//! .ods workbook bytes → matrices or a file error; never a panic, hang or
//! runaway allocation (see common/workbook.rs).
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common/workbook.rs"]
mod workbook;

fuzz_target!(|data: &[u8]| workbook::check("ods", data));
