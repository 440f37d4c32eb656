using System;
using System.Runtime.CompilerServices;
using System.Runtime.Intrinsics;

namespace GraviRayTrace.Numerics;

/// <summary>
/// Doubles operated on together: the tracer's arithmetic, written once against this interface and compiled by the JIT
/// for each width (a struct type argument, so calls are direct and nothing boxes). The packets have sixteen lanes in
/// every register width, so their bookkeeping has one shape; <see cref="Lane1"/> is one ray, the scalar tracer's.
/// </summary>
/// <remarks>
/// <para>
/// Every operation is the IEEE operation of each lane, exactly as the scalar code does it: no fused multiply-add,
/// and rounding, comparison and selection that match the scalar operators bit for bit. So a packet's lanes give the
/// scalar path's bits whichever implementation runs (the packet tests run all three).
/// </para>
/// <para>
/// Masks are lanes with all bits set (true) or none (false), as the vector comparisons return them. The integer work
/// of the exponent is done in doubles (<see cref="Exponent"/>, <see cref="Pow2"/>), because 64-bit integer
/// conversions have no AVX2 instruction: the same code then runs in registers on every width.
/// </para>
/// </remarks>
/// <typeparam name="TSelf">The implementing struct.</typeparam>
internal interface ILanes<TSelf>
    where TSelf : struct, ILanes<TSelf>
{
    /// <summary>Gets a value indicating whether this width runs in hardware registers here.</summary>
    static abstract bool IsHardwareAccelerated { get; }

    static abstract TSelf operator +(TSelf a, TSelf b);

    static abstract TSelf operator -(TSelf a, TSelf b);

    static abstract TSelf operator *(TSelf a, TSelf b);

    static abstract TSelf operator /(TSelf a, TSelf b);

    static abstract TSelf operator -(TSelf a);

    static abstract TSelf operator &(TSelf a, TSelf b);

    static abstract TSelf operator |(TSelf a, TSelf b);

    static abstract TSelf operator ~(TSelf a);

    /// <summary>Every lane <paramref name="x"/>.</summary>
    static abstract TSelf Create(double x);

    /// <summary>The lanes' count of consecutive doubles from <paramref name="first"/>.</summary>
    static abstract TSelf Load(ref double first);

    /// <summary>Writes the lanes to consecutive doubles from <paramref name="first"/>.</summary>
    static abstract void Store(TSelf value, ref double first);

    /// <summary>Lanes of <paramref name="whenTrue"/> where <paramref name="mask"/> is set, else of <paramref name="whenFalse"/>.</summary>
    static abstract TSelf Select(TSelf mask, TSelf whenTrue, TSelf whenFalse);

    /// <summary>The mask of a == b (false where either is NaN).</summary>
    static abstract TSelf Equal(TSelf a, TSelf b);

    /// <summary>The mask of a &lt; b.</summary>
    static abstract TSelf Less(TSelf a, TSelf b);

    /// <summary>The mask of a &lt;= b.</summary>
    static abstract TSelf LessOrEqual(TSelf a, TSelf b);

    /// <summary>The mask of a &gt; b.</summary>
    static abstract TSelf Greater(TSelf a, TSelf b);

    /// <summary>|x| per lane (the sign bit cleared, as <see cref="System.Math.Abs(double)"/>).</summary>
    static abstract TSelf Abs(TSelf x);

    /// <summary>
    /// The larger of each pair, as <see cref="System.Math.Max(double, double)"/> for the values a packet meets: a NaN
    /// lane gives NaN, and +0 is larger than -0.
    /// </summary>
    static abstract TSelf Max(TSelf a, TSelf b);

    /// <summary>Rounded to the nearest whole number, ties to even, as <see cref="System.Math.Round(double)"/>.</summary>
    static abstract TSelf Round(TSelf x);

    /// <summary>The largest whole number not above each lane, as <see cref="System.Math.Floor(double)"/>.</summary>
    static abstract TSelf Floor(TSelf x);

    /// <summary>The mask of lanes that are NaN.</summary>
    static abstract TSelf IsNaN(TSelf x);

    /// <summary>Whether every lane of the mask is set.</summary>
    static abstract bool All(TSelf mask);

    /// <summary>The mask as bits, lane l in bit l.</summary>
    static abstract uint Bits(TSelf mask);

    /// <summary>The smaller of each pair, as <see cref="System.Math.Min(double, double)"/> for the values a packet meets: a NaN lane gives NaN.</summary>
    static abstract TSelf Min(TSelf a, TSelf b);

    /// <summary>The square root of each lane, correctly rounded, as <see cref="System.Math.Sqrt(double)"/>.</summary>
    static abstract TSelf Sqrt(TSelf x);

    /// <summary>The biased binary exponent of each lane (0 to 2047, the sign ignored), as a double.</summary>
    static abstract TSelf Exponent(TSelf x);

    /// <summary>2^k for lanes holding whole numbers k from -1022 to 1023.</summary>
    static abstract TSelf Pow2(TSelf k);
}

/// <summary>Bit helpers shared by the implementations of <see cref="ILanes{TSelf}"/>.</summary>
internal static class LaneBits
{
    /// <summary>2^52 as a double: adding it to a whole number from 0 to 2^52 puts the number in the low mantissa bits.</summary>
    public const double Magic = 4503599627370496.0;

    /// <summary>The bits of <see cref="Magic"/>.</summary>
    public const long MagicBits = 0x4330000000000000;

    /// <summary>The lanes of every width.</summary>
    public const int Count = 16;
}

/// <summary>
/// One lane: a double, with the scalar operators. The tracer's shared arithmetic at this width is the scalar tracer's
/// own code (the JIT inlines every operation to the plain double one), so the scalar and packet paths are one source.
/// </summary>
/// <remarks>
/// A mask is a double with all bits set (true) or none (false), as a vector lane's; the selections test its bits.
/// </remarks>
internal readonly struct Lane1 : ILanes<Lane1>
{
    private readonly double _v;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public Lane1(double v)
    {
        _v = v;
    }

    /// <summary>Gets the lane's double.</summary>
    public double Value
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => _v;
    }

    public static bool IsHardwareAccelerated => true;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static implicit operator Lane1(double v) => new(v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 operator +(Lane1 a, Lane1 b) => new(a._v + b._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 operator -(Lane1 a, Lane1 b) => new(a._v - b._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 operator *(Lane1 a, Lane1 b) => new(a._v * b._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 operator /(Lane1 a, Lane1 b) => new(a._v / b._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 operator -(Lane1 a) => new(-a._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 operator &(Lane1 a, Lane1 b) => Of(V(a) & V(b));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 operator |(Lane1 a, Lane1 b) => Of(V(a) | V(b));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 operator ~(Lane1 a) => Of(~V(a));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Create(double x) => new(x);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Load(ref double first) => new(first);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static void Store(Lane1 value, ref double first) => first = value._v;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Select(Lane1 mask, Lane1 whenTrue, Lane1 whenFalse) => IsSet(mask) ? whenTrue : whenFalse;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Equal(Lane1 a, Lane1 b) => Of(Vector128.Equals(V(a), V(b)));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Less(Lane1 a, Lane1 b) => Of(Vector128.LessThan(V(a), V(b)));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 LessOrEqual(Lane1 a, Lane1 b) => Of(Vector128.LessThanOrEqual(V(a), V(b)));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Greater(Lane1 a, Lane1 b) => Of(Vector128.GreaterThan(V(a), V(b)));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Abs(Lane1 x) => new(Math.Abs(x._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Max(Lane1 a, Lane1 b) => new(Math.Max(a._v, b._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Min(Lane1 a, Lane1 b) => new(Math.Min(a._v, b._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Round(Lane1 x) => new(Math.Round(x._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Floor(Lane1 x) => new(Math.Floor(x._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 IsNaN(Lane1 x) => Of(Vector128.IsNaN(V(x)));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static bool All(Lane1 mask) => IsSet(mask);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static uint Bits(Lane1 mask) => V(mask).ExtractMostSignificantBits() & 1;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Sqrt(Lane1 x) => new(Math.Sqrt(x._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Exponent(Lane1 x) => new((BitConverter.DoubleToInt64Bits(x._v) >> 52) & 0x7ff);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Pow2(Lane1 k) => new(BitConverter.Int64BitsToDouble(((long)k._v + 1023) << 52));

    /// <summary>The mask of a flag: all bits set for true, none for false.</summary>
    /// <param name="value">The flag.</param>
    /// <returns>The mask.</returns>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lane1 Mask(bool value) => value ? Equal(0, 0) : 0;

    /// <summary>Whether a mask is set (its sign bit: a mask has all bits or none).</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static bool IsSet(Lane1 mask) => (V(mask).ExtractMostSignificantBits() & 1) != 0;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector128<double> V(Lane1 x) => Vector128.CreateScalarUnsafe(x._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Lane1 Of(Vector128<double> v) => new(v.ToScalar());
}

/// <summary>Sixteen lanes in two AVX-512 registers.</summary>
/// <remarks>
/// The packet's arithmetic is a chain of dependent operations per stage (the sine's polynomial, its divisions), so one
/// register's worth of rays leaves the processor waiting on latencies: the registers here are independent chains that
/// fill each other's waits. Sixteen lanes in two AVX-512 registers traced 1.13 to 1.3 times the rays a second of eight
/// in one (README).
/// </remarks>
internal readonly struct Lanes512 : ILanes<Lanes512>
{
    private readonly Vector512<double> _v0;
    private readonly Vector512<double> _v1;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private Lanes512(Vector512<double> v0, Vector512<double> v1)
    {
        _v0 = v0;
        _v1 = v1;
    }

    public static bool IsHardwareAccelerated => Vector512.IsHardwareAccelerated || System.Runtime.Intrinsics.X86.Avx512F.IsSupported;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator +(Lanes512 a, Lanes512 b) => new(a._v0 + b._v0, a._v1 + b._v1);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator -(Lanes512 a, Lanes512 b) => new(a._v0 - b._v0, a._v1 - b._v1);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator *(Lanes512 a, Lanes512 b) => new(a._v0 * b._v0, a._v1 * b._v1);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator /(Lanes512 a, Lanes512 b) => new(a._v0 / b._v0, a._v1 / b._v1);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator &(Lanes512 a, Lanes512 b) => new(a._v0 & b._v0, a._v1 & b._v1);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator |(Lanes512 a, Lanes512 b) => new(a._v0 | b._v0, a._v1 | b._v1);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator -(Lanes512 a) => new(-a._v0, -a._v1);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator ~(Lanes512 a) => new(~a._v0, ~a._v1);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Create(double x)
    {
        Vector512<double> v = Vector512.Create(x);
        return new(v, v);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Load(ref double first) => new(Vector512.LoadUnsafe(ref first), Vector512.LoadUnsafe(ref first, 8));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static void Store(Lanes512 value, ref double first)
    {
        value._v0.StoreUnsafe(ref first);
        value._v1.StoreUnsafe(ref first, 8);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Select(Lanes512 mask, Lanes512 whenTrue, Lanes512 whenFalse) => new(Vector512.ConditionalSelect(mask._v0, whenTrue._v0, whenFalse._v0), Vector512.ConditionalSelect(mask._v1, whenTrue._v1, whenFalse._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Equal(Lanes512 a, Lanes512 b) => new(Vector512.Equals(a._v0, b._v0), Vector512.Equals(a._v1, b._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Less(Lanes512 a, Lanes512 b) => new(Vector512.LessThan(a._v0, b._v0), Vector512.LessThan(a._v1, b._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 LessOrEqual(Lanes512 a, Lanes512 b) => new(Vector512.LessThanOrEqual(a._v0, b._v0), Vector512.LessThanOrEqual(a._v1, b._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Greater(Lanes512 a, Lanes512 b) => new(Vector512.GreaterThan(a._v0, b._v0), Vector512.GreaterThan(a._v1, b._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Max(Lanes512 a, Lanes512 b) => new(Vector512.Max(a._v0, b._v0), Vector512.Max(a._v1, b._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Min(Lanes512 a, Lanes512 b) => new(Vector512.Min(a._v0, b._v0), Vector512.Min(a._v1, b._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Sqrt(Lanes512 x) => new(Vector512.Sqrt(x._v0), Vector512.Sqrt(x._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Abs(Lanes512 x) => new(Vector512.Abs(x._v0), Vector512.Abs(x._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Round(Lanes512 x) => new(Vector512.Round(x._v0), Vector512.Round(x._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Floor(Lanes512 x) => new(Vector512.Floor(x._v0), Vector512.Floor(x._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 IsNaN(Lanes512 x) => new(Vector512.IsNaN(x._v0), Vector512.IsNaN(x._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static bool All(Lanes512 mask) => Vector512.EqualsAll((mask._v0 & mask._v1).AsInt64(), Vector512<long>.AllBitsSet);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static uint Bits(Lanes512 mask) => (uint)mask._v0.ExtractMostSignificantBits() | ((uint)mask._v1.ExtractMostSignificantBits() << 8);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Exponent(Lanes512 x) => new(Exponent(x._v0), Exponent(x._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Pow2(Lanes512 k) => new(Pow2(k._v0), Pow2(k._v1));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector512<double> Exponent(Vector512<double> x) =>
        (Vector512.ShiftRightLogical(x.AsInt64(), 52) & Vector512.Create(0x7ffL) | Vector512.Create(LaneBits.MagicBits)).AsDouble() - Vector512.Create(LaneBits.Magic);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector512<double> Pow2(Vector512<double> k) =>
        Vector512.ShiftLeft((k + Vector512.Create(1023.0 + LaneBits.Magic)).AsInt64(), 52).AsDouble();
}

/// <summary>Sixteen lanes in four 256-bit registers (AVX2), four independent chains.</summary>
internal readonly struct Lanes256 : ILanes<Lanes256>
{
    private readonly Vector256<double> _v0;
    private readonly Vector256<double> _v1;
    private readonly Vector256<double> _v2;
    private readonly Vector256<double> _v3;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private Lanes256(Vector256<double> v0, Vector256<double> v1, Vector256<double> v2, Vector256<double> v3)
    {
        _v0 = v0;
        _v1 = v1;
        _v2 = v2;
        _v3 = v3;
    }

    public static bool IsHardwareAccelerated => Vector256.IsHardwareAccelerated;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator +(Lanes256 a, Lanes256 b) => new(a._v0 + b._v0, a._v1 + b._v1, a._v2 + b._v2, a._v3 + b._v3);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator -(Lanes256 a, Lanes256 b) => new(a._v0 - b._v0, a._v1 - b._v1, a._v2 - b._v2, a._v3 - b._v3);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator *(Lanes256 a, Lanes256 b) => new(a._v0 * b._v0, a._v1 * b._v1, a._v2 * b._v2, a._v3 * b._v3);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator /(Lanes256 a, Lanes256 b) => new(a._v0 / b._v0, a._v1 / b._v1, a._v2 / b._v2, a._v3 / b._v3);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator &(Lanes256 a, Lanes256 b) => new(a._v0 & b._v0, a._v1 & b._v1, a._v2 & b._v2, a._v3 & b._v3);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator |(Lanes256 a, Lanes256 b) => new(a._v0 | b._v0, a._v1 | b._v1, a._v2 | b._v2, a._v3 | b._v3);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator -(Lanes256 a) => new(-a._v0, -a._v1, -a._v2, -a._v3);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator ~(Lanes256 a) => new(~a._v0, ~a._v1, ~a._v2, ~a._v3);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Create(double x)
    {
        Vector256<double> v = Vector256.Create(x);
        return new(v, v, v, v);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Load(ref double first) => new(Vector256.LoadUnsafe(ref first), Vector256.LoadUnsafe(ref first, 4), Vector256.LoadUnsafe(ref first, 8), Vector256.LoadUnsafe(ref first, 12));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static void Store(Lanes256 value, ref double first)
    {
        value._v0.StoreUnsafe(ref first);
        value._v1.StoreUnsafe(ref first, 4);
        value._v2.StoreUnsafe(ref first, 8);
        value._v3.StoreUnsafe(ref first, 12);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Select(Lanes256 mask, Lanes256 whenTrue, Lanes256 whenFalse) => new(Vector256.ConditionalSelect(mask._v0, whenTrue._v0, whenFalse._v0), Vector256.ConditionalSelect(mask._v1, whenTrue._v1, whenFalse._v1), Vector256.ConditionalSelect(mask._v2, whenTrue._v2, whenFalse._v2), Vector256.ConditionalSelect(mask._v3, whenTrue._v3, whenFalse._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Equal(Lanes256 a, Lanes256 b) => new(Vector256.Equals(a._v0, b._v0), Vector256.Equals(a._v1, b._v1), Vector256.Equals(a._v2, b._v2), Vector256.Equals(a._v3, b._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Less(Lanes256 a, Lanes256 b) => new(Vector256.LessThan(a._v0, b._v0), Vector256.LessThan(a._v1, b._v1), Vector256.LessThan(a._v2, b._v2), Vector256.LessThan(a._v3, b._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 LessOrEqual(Lanes256 a, Lanes256 b) => new(Vector256.LessThanOrEqual(a._v0, b._v0), Vector256.LessThanOrEqual(a._v1, b._v1), Vector256.LessThanOrEqual(a._v2, b._v2), Vector256.LessThanOrEqual(a._v3, b._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Greater(Lanes256 a, Lanes256 b) => new(Vector256.GreaterThan(a._v0, b._v0), Vector256.GreaterThan(a._v1, b._v1), Vector256.GreaterThan(a._v2, b._v2), Vector256.GreaterThan(a._v3, b._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Max(Lanes256 a, Lanes256 b) => new(Vector256.Max(a._v0, b._v0), Vector256.Max(a._v1, b._v1), Vector256.Max(a._v2, b._v2), Vector256.Max(a._v3, b._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Min(Lanes256 a, Lanes256 b) => new(Vector256.Min(a._v0, b._v0), Vector256.Min(a._v1, b._v1), Vector256.Min(a._v2, b._v2), Vector256.Min(a._v3, b._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Sqrt(Lanes256 x) => new(Vector256.Sqrt(x._v0), Vector256.Sqrt(x._v1), Vector256.Sqrt(x._v2), Vector256.Sqrt(x._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Abs(Lanes256 x) => new(Vector256.Abs(x._v0), Vector256.Abs(x._v1), Vector256.Abs(x._v2), Vector256.Abs(x._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Round(Lanes256 x) => new(Vector256.Round(x._v0), Vector256.Round(x._v1), Vector256.Round(x._v2), Vector256.Round(x._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Floor(Lanes256 x) => new(Vector256.Floor(x._v0), Vector256.Floor(x._v1), Vector256.Floor(x._v2), Vector256.Floor(x._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 IsNaN(Lanes256 x) => new(Vector256.IsNaN(x._v0), Vector256.IsNaN(x._v1), Vector256.IsNaN(x._v2), Vector256.IsNaN(x._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static bool All(Lanes256 mask) => Vector256.EqualsAll((mask._v0 & mask._v1 & mask._v2 & mask._v3).AsInt64(), Vector256<long>.AllBitsSet);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static uint Bits(Lanes256 mask) => (uint)mask._v0.ExtractMostSignificantBits() | ((uint)mask._v1.ExtractMostSignificantBits() << 4) | ((uint)mask._v2.ExtractMostSignificantBits() << 8) | ((uint)mask._v3.ExtractMostSignificantBits() << 12);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Exponent(Lanes256 x) => new(Exponent(x._v0), Exponent(x._v1), Exponent(x._v2), Exponent(x._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Pow2(Lanes256 k) => new(Pow2(k._v0), Pow2(k._v1), Pow2(k._v2), Pow2(k._v3));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector256<double> Exponent(Vector256<double> x) =>
        (Vector256.ShiftRightLogical(x.AsInt64(), 52) & Vector256.Create(0x7ffL) | Vector256.Create(LaneBits.MagicBits)).AsDouble() - Vector256.Create(LaneBits.Magic);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector256<double> Pow2(Vector256<double> k) =>
        Vector256.ShiftLeft((k + Vector256.Create(1023.0 + LaneBits.Magic)).AsInt64(), 52).AsDouble();
}

/// <summary>Sixteen lanes in eight 128-bit registers (NEON on Arm64, SSE on x64 without AVX2), eight independent chains.</summary>
internal readonly struct Lanes128 : ILanes<Lanes128>
{
    private readonly Vector128<double> _v0;
    private readonly Vector128<double> _v1;
    private readonly Vector128<double> _v2;
    private readonly Vector128<double> _v3;
    private readonly Vector128<double> _v4;
    private readonly Vector128<double> _v5;
    private readonly Vector128<double> _v6;
    private readonly Vector128<double> _v7;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private Lanes128(Vector128<double> v0, Vector128<double> v1, Vector128<double> v2, Vector128<double> v3, Vector128<double> v4, Vector128<double> v5, Vector128<double> v6, Vector128<double> v7)
    {
        _v0 = v0;
        _v1 = v1;
        _v2 = v2;
        _v3 = v3;
        _v4 = v4;
        _v5 = v5;
        _v6 = v6;
        _v7 = v7;
    }

    public static bool IsHardwareAccelerated => Vector128.IsHardwareAccelerated;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator +(Lanes128 a, Lanes128 b) => new(a._v0 + b._v0, a._v1 + b._v1, a._v2 + b._v2, a._v3 + b._v3, a._v4 + b._v4, a._v5 + b._v5, a._v6 + b._v6, a._v7 + b._v7);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator -(Lanes128 a, Lanes128 b) => new(a._v0 - b._v0, a._v1 - b._v1, a._v2 - b._v2, a._v3 - b._v3, a._v4 - b._v4, a._v5 - b._v5, a._v6 - b._v6, a._v7 - b._v7);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator *(Lanes128 a, Lanes128 b) => new(a._v0 * b._v0, a._v1 * b._v1, a._v2 * b._v2, a._v3 * b._v3, a._v4 * b._v4, a._v5 * b._v5, a._v6 * b._v6, a._v7 * b._v7);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator /(Lanes128 a, Lanes128 b) => new(a._v0 / b._v0, a._v1 / b._v1, a._v2 / b._v2, a._v3 / b._v3, a._v4 / b._v4, a._v5 / b._v5, a._v6 / b._v6, a._v7 / b._v7);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator &(Lanes128 a, Lanes128 b) => new(a._v0 & b._v0, a._v1 & b._v1, a._v2 & b._v2, a._v3 & b._v3, a._v4 & b._v4, a._v5 & b._v5, a._v6 & b._v6, a._v7 & b._v7);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator |(Lanes128 a, Lanes128 b) => new(a._v0 | b._v0, a._v1 | b._v1, a._v2 | b._v2, a._v3 | b._v3, a._v4 | b._v4, a._v5 | b._v5, a._v6 | b._v6, a._v7 | b._v7);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator -(Lanes128 a) => new(-a._v0, -a._v1, -a._v2, -a._v3, -a._v4, -a._v5, -a._v6, -a._v7);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator ~(Lanes128 a) => new(~a._v0, ~a._v1, ~a._v2, ~a._v3, ~a._v4, ~a._v5, ~a._v6, ~a._v7);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Create(double x)
    {
        Vector128<double> v = Vector128.Create(x);
        return new(v, v, v, v, v, v, v, v);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Load(ref double first) => new(Vector128.LoadUnsafe(ref first), Vector128.LoadUnsafe(ref first, 2), Vector128.LoadUnsafe(ref first, 4), Vector128.LoadUnsafe(ref first, 6), Vector128.LoadUnsafe(ref first, 8), Vector128.LoadUnsafe(ref first, 10), Vector128.LoadUnsafe(ref first, 12), Vector128.LoadUnsafe(ref first, 14));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static void Store(Lanes128 value, ref double first)
    {
        value._v0.StoreUnsafe(ref first);
        value._v1.StoreUnsafe(ref first, 2);
        value._v2.StoreUnsafe(ref first, 4);
        value._v3.StoreUnsafe(ref first, 6);
        value._v4.StoreUnsafe(ref first, 8);
        value._v5.StoreUnsafe(ref first, 10);
        value._v6.StoreUnsafe(ref first, 12);
        value._v7.StoreUnsafe(ref first, 14);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Select(Lanes128 mask, Lanes128 whenTrue, Lanes128 whenFalse) => new(Vector128.ConditionalSelect(mask._v0, whenTrue._v0, whenFalse._v0), Vector128.ConditionalSelect(mask._v1, whenTrue._v1, whenFalse._v1), Vector128.ConditionalSelect(mask._v2, whenTrue._v2, whenFalse._v2), Vector128.ConditionalSelect(mask._v3, whenTrue._v3, whenFalse._v3), Vector128.ConditionalSelect(mask._v4, whenTrue._v4, whenFalse._v4), Vector128.ConditionalSelect(mask._v5, whenTrue._v5, whenFalse._v5), Vector128.ConditionalSelect(mask._v6, whenTrue._v6, whenFalse._v6), Vector128.ConditionalSelect(mask._v7, whenTrue._v7, whenFalse._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Equal(Lanes128 a, Lanes128 b) => new(Vector128.Equals(a._v0, b._v0), Vector128.Equals(a._v1, b._v1), Vector128.Equals(a._v2, b._v2), Vector128.Equals(a._v3, b._v3), Vector128.Equals(a._v4, b._v4), Vector128.Equals(a._v5, b._v5), Vector128.Equals(a._v6, b._v6), Vector128.Equals(a._v7, b._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Less(Lanes128 a, Lanes128 b) => new(Vector128.LessThan(a._v0, b._v0), Vector128.LessThan(a._v1, b._v1), Vector128.LessThan(a._v2, b._v2), Vector128.LessThan(a._v3, b._v3), Vector128.LessThan(a._v4, b._v4), Vector128.LessThan(a._v5, b._v5), Vector128.LessThan(a._v6, b._v6), Vector128.LessThan(a._v7, b._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 LessOrEqual(Lanes128 a, Lanes128 b) => new(Vector128.LessThanOrEqual(a._v0, b._v0), Vector128.LessThanOrEqual(a._v1, b._v1), Vector128.LessThanOrEqual(a._v2, b._v2), Vector128.LessThanOrEqual(a._v3, b._v3), Vector128.LessThanOrEqual(a._v4, b._v4), Vector128.LessThanOrEqual(a._v5, b._v5), Vector128.LessThanOrEqual(a._v6, b._v6), Vector128.LessThanOrEqual(a._v7, b._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Greater(Lanes128 a, Lanes128 b) => new(Vector128.GreaterThan(a._v0, b._v0), Vector128.GreaterThan(a._v1, b._v1), Vector128.GreaterThan(a._v2, b._v2), Vector128.GreaterThan(a._v3, b._v3), Vector128.GreaterThan(a._v4, b._v4), Vector128.GreaterThan(a._v5, b._v5), Vector128.GreaterThan(a._v6, b._v6), Vector128.GreaterThan(a._v7, b._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Max(Lanes128 a, Lanes128 b) => new(Vector128.Max(a._v0, b._v0), Vector128.Max(a._v1, b._v1), Vector128.Max(a._v2, b._v2), Vector128.Max(a._v3, b._v3), Vector128.Max(a._v4, b._v4), Vector128.Max(a._v5, b._v5), Vector128.Max(a._v6, b._v6), Vector128.Max(a._v7, b._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Min(Lanes128 a, Lanes128 b) => new(Vector128.Min(a._v0, b._v0), Vector128.Min(a._v1, b._v1), Vector128.Min(a._v2, b._v2), Vector128.Min(a._v3, b._v3), Vector128.Min(a._v4, b._v4), Vector128.Min(a._v5, b._v5), Vector128.Min(a._v6, b._v6), Vector128.Min(a._v7, b._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Sqrt(Lanes128 x) => new(Vector128.Sqrt(x._v0), Vector128.Sqrt(x._v1), Vector128.Sqrt(x._v2), Vector128.Sqrt(x._v3), Vector128.Sqrt(x._v4), Vector128.Sqrt(x._v5), Vector128.Sqrt(x._v6), Vector128.Sqrt(x._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Abs(Lanes128 x) => new(Vector128.Abs(x._v0), Vector128.Abs(x._v1), Vector128.Abs(x._v2), Vector128.Abs(x._v3), Vector128.Abs(x._v4), Vector128.Abs(x._v5), Vector128.Abs(x._v6), Vector128.Abs(x._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Round(Lanes128 x) => new(Vector128.Round(x._v0), Vector128.Round(x._v1), Vector128.Round(x._v2), Vector128.Round(x._v3), Vector128.Round(x._v4), Vector128.Round(x._v5), Vector128.Round(x._v6), Vector128.Round(x._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Floor(Lanes128 x) => new(Vector128.Floor(x._v0), Vector128.Floor(x._v1), Vector128.Floor(x._v2), Vector128.Floor(x._v3), Vector128.Floor(x._v4), Vector128.Floor(x._v5), Vector128.Floor(x._v6), Vector128.Floor(x._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 IsNaN(Lanes128 x) => new(Vector128.IsNaN(x._v0), Vector128.IsNaN(x._v1), Vector128.IsNaN(x._v2), Vector128.IsNaN(x._v3), Vector128.IsNaN(x._v4), Vector128.IsNaN(x._v5), Vector128.IsNaN(x._v6), Vector128.IsNaN(x._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static bool All(Lanes128 mask) => Vector128.EqualsAll((mask._v0 & mask._v1 & mask._v2 & mask._v3 & mask._v4 & mask._v5 & mask._v6 & mask._v7).AsInt64(), Vector128<long>.AllBitsSet);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static uint Bits(Lanes128 mask) => (uint)mask._v0.ExtractMostSignificantBits() | ((uint)mask._v1.ExtractMostSignificantBits() << 2) | ((uint)mask._v2.ExtractMostSignificantBits() << 4) | ((uint)mask._v3.ExtractMostSignificantBits() << 6) | ((uint)mask._v4.ExtractMostSignificantBits() << 8) | ((uint)mask._v5.ExtractMostSignificantBits() << 10) | ((uint)mask._v6.ExtractMostSignificantBits() << 12) | ((uint)mask._v7.ExtractMostSignificantBits() << 14);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Exponent(Lanes128 x) => new(Exponent(x._v0), Exponent(x._v1), Exponent(x._v2), Exponent(x._v3), Exponent(x._v4), Exponent(x._v5), Exponent(x._v6), Exponent(x._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Pow2(Lanes128 k) => new(Pow2(k._v0), Pow2(k._v1), Pow2(k._v2), Pow2(k._v3), Pow2(k._v4), Pow2(k._v5), Pow2(k._v6), Pow2(k._v7));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector128<double> Exponent(Vector128<double> x) =>
        (Vector128.ShiftRightLogical(x.AsInt64(), 52) & Vector128.Create(0x7ffL) | Vector128.Create(LaneBits.MagicBits)).AsDouble() - Vector128.Create(LaneBits.Magic);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector128<double> Pow2(Vector128<double> k) =>
        Vector128.ShiftLeft((k + Vector128.Create(1023.0 + LaneBits.Magic)).AsInt64(), 52).AsDouble();
}
