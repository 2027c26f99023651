//! The stack's high-water mark. cortex-m-rt's `paint-stack` feature fills the RAM between the
//! end of the statics (`__sheap`) and the top of the stack (`_stack_start`) with
//! [`STACK_PAINT_VALUE`] before `main`; the stack grows down from the top, so the lowest word
//! that no longer holds the paint is the deepest the stack has reached.

use cortex_m_rt::STACK_PAINT_VALUE;

extern "C" {
    /// The top of the stack (cortex-m-rt's `link.x`).
    static _stack_start: u32;
    /// The end of the statics, where the painted region begins (cortex-m-rt's `link.x`).
    static __sheap: u32;
}

/// The deepest stack use so far and the size of the stack region, in bytes.
#[derive(Clone, Copy, Debug)]
pub struct StackUse {
    pub used: u32,
    pub size: u32,
}

/// Scans the painted region from its bottom for the first word the stack has overwritten.
pub fn high_water() -> StackUse {
    // Taking the address of a linker symbol reads nothing.
    let (bottom, top) = (
        core::ptr::addr_of!(__sheap) as usize,
        core::ptr::addr_of!(_stack_start) as usize,
    );
    let mut deepest = top;
    let mut address = bottom;
    while address < top {
        // SAFETY: [__sheap, _stack_start) is RAM owned by the stack, word-aligned (cortex-m-rt
        // asserts both symbols are multiples of 4); reading it has no side effect.
        let word = unsafe { core::ptr::read_volatile(address as *const u32) };
        if word != STACK_PAINT_VALUE {
            deepest = address;
            break;
        }
        address += 4;
    }
    StackUse {
        used: (top - deepest) as u32,
        size: (top - bottom) as u32,
    }
}
