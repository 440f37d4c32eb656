using System.Runtime.CompilerServices;

// The library's locals are not zeroed on entry: C#'s definite assignment already forbids reading one before it is
// written (the library has no stackalloc), and the zeroing was real work in the hot loop: every out local of a
// packet's lanes, 128 bytes each, was cleared in 16-byte stores before the call that writes it, and a packet run
// cleared its whole state (about 22 KB) before assigning it.
[module: SkipLocalsInit]
