using System.Runtime.CompilerServices;

// The library's locals are not zeroed on entry: C#'s definite assignment already forbids reading one before it is
// written (the library has no stackalloc), and the zeroing was real work in the hot loop: every out local of a
// packet's lanes, 128 bytes each, was cleared in 16-byte stores before the call that writes it. (A struct made with
// new, as a packet run's state, is still cleared: that is the constructor's, not the locals'.)
[module: SkipLocalsInit]
