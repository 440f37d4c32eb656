using System.Runtime.CompilerServices;
using System.Runtime.Intrinsics;

namespace GraviRayTrace.Numerics;

/// <summary>
/// Eight doubles operated on together: the arithmetic of a ray packet, written once against this interface and compiled
/// by the JIT for each register width (a struct type argument, so calls are direct and nothing boxes). Eight lanes for
/// every width, so the packet's bookkeeping has one shape.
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

    /// <summary>Eight consecutive doubles from <paramref name="first"/>.</summary>
    static abstract TSelf Load(ref double first);

    /// <summary>Writes the lanes to eight consecutive doubles from <paramref name="first"/>.</summary>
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

    /// <summary>Rounded toward zero, as <see cref="System.Math.Truncate(double)"/>.</summary>
    static abstract TSelf Truncate(TSelf x);

    /// <summary>The mask of lanes that are NaN.</summary>
    static abstract TSelf IsNaN(TSelf x);

    /// <summary>Whether every lane of the mask is set.</summary>
    static abstract bool All(TSelf mask);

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
}

/// <summary>Eight lanes in one AVX-512 register.</summary>
internal readonly struct Lanes512 : ILanes<Lanes512>
{
    private readonly Vector512<double> _v;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private Lanes512(Vector512<double> v) => _v = v;

    public static bool IsHardwareAccelerated => Vector512.IsHardwareAccelerated || System.Runtime.Intrinsics.X86.Avx512F.IsSupported;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator +(Lanes512 a, Lanes512 b) => new(a._v + b._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator -(Lanes512 a, Lanes512 b) => new(a._v - b._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator *(Lanes512 a, Lanes512 b) => new(a._v * b._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator /(Lanes512 a, Lanes512 b) => new(a._v / b._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator -(Lanes512 a) => new(-a._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator &(Lanes512 a, Lanes512 b) => new(a._v & b._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator |(Lanes512 a, Lanes512 b) => new(a._v | b._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 operator ~(Lanes512 a) => new(~a._v);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Create(double x) => new(Vector512.Create(x));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Load(ref double first) => new(Vector512.LoadUnsafe(ref first));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static void Store(Lanes512 value, ref double first) => value._v.StoreUnsafe(ref first);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Select(Lanes512 mask, Lanes512 whenTrue, Lanes512 whenFalse) => new(Vector512.ConditionalSelect(mask._v, whenTrue._v, whenFalse._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Equal(Lanes512 a, Lanes512 b) => new(Vector512.Equals(a._v, b._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Less(Lanes512 a, Lanes512 b) => new(Vector512.LessThan(a._v, b._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 LessOrEqual(Lanes512 a, Lanes512 b) => new(Vector512.LessThanOrEqual(a._v, b._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Greater(Lanes512 a, Lanes512 b) => new(Vector512.GreaterThan(a._v, b._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Abs(Lanes512 x) => new(Vector512.Abs(x._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Max(Lanes512 a, Lanes512 b) => new(Vector512.Max(a._v, b._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Round(Lanes512 x) => new(Vector512.Round(x._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Floor(Lanes512 x) => new(Vector512.Floor(x._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Truncate(Lanes512 x) => new(Vector512.Truncate(x._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 IsNaN(Lanes512 x) => new(Vector512.IsNaN(x._v));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static bool All(Lanes512 mask) => Vector512.EqualsAll(mask._v.AsInt64(), Vector512<long>.AllBitsSet);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Exponent(Lanes512 x) =>
        new((Vector512.ShiftRightLogical(x._v.AsInt64(), 52) & Vector512.Create(0x7ffL) | Vector512.Create(LaneBits.MagicBits)).AsDouble() - Vector512.Create(LaneBits.Magic));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes512 Pow2(Lanes512 k) =>
        new(Vector512.ShiftLeft((k._v + Vector512.Create(1023.0 + LaneBits.Magic)).AsInt64(), 52).AsDouble());

}

/// <summary>Eight lanes in two 256-bit registers (AVX2): the halves run as two independent chains.</summary>
internal readonly struct Lanes256 : ILanes<Lanes256>
{
    private readonly Vector256<double> _lo;
    private readonly Vector256<double> _hi;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private Lanes256(Vector256<double> lo, Vector256<double> hi)
    {
        _lo = lo;
        _hi = hi;
    }

    public static bool IsHardwareAccelerated => Vector256.IsHardwareAccelerated;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator +(Lanes256 a, Lanes256 b) => new(a._lo + b._lo, a._hi + b._hi);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator -(Lanes256 a, Lanes256 b) => new(a._lo - b._lo, a._hi - b._hi);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator *(Lanes256 a, Lanes256 b) => new(a._lo * b._lo, a._hi * b._hi);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator /(Lanes256 a, Lanes256 b) => new(a._lo / b._lo, a._hi / b._hi);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator -(Lanes256 a) => new(-a._lo, -a._hi);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator &(Lanes256 a, Lanes256 b) => new(a._lo & b._lo, a._hi & b._hi);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator |(Lanes256 a, Lanes256 b) => new(a._lo | b._lo, a._hi | b._hi);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 operator ~(Lanes256 a) => new(~a._lo, ~a._hi);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Create(double x)
    {
        Vector256<double> v = Vector256.Create(x);
        return new(v, v);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Load(ref double first) => new(Vector256.LoadUnsafe(ref first), Vector256.LoadUnsafe(ref first, 4));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static void Store(Lanes256 value, ref double first)
    {
        value._lo.StoreUnsafe(ref first);
        value._hi.StoreUnsafe(ref first, 4);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Select(Lanes256 mask, Lanes256 whenTrue, Lanes256 whenFalse) =>
        new(Vector256.ConditionalSelect(mask._lo, whenTrue._lo, whenFalse._lo), Vector256.ConditionalSelect(mask._hi, whenTrue._hi, whenFalse._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Equal(Lanes256 a, Lanes256 b) => new(Vector256.Equals(a._lo, b._lo), Vector256.Equals(a._hi, b._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Less(Lanes256 a, Lanes256 b) => new(Vector256.LessThan(a._lo, b._lo), Vector256.LessThan(a._hi, b._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 LessOrEqual(Lanes256 a, Lanes256 b) => new(Vector256.LessThanOrEqual(a._lo, b._lo), Vector256.LessThanOrEqual(a._hi, b._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Greater(Lanes256 a, Lanes256 b) => new(Vector256.GreaterThan(a._lo, b._lo), Vector256.GreaterThan(a._hi, b._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Abs(Lanes256 x) => new(Vector256.Abs(x._lo), Vector256.Abs(x._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Max(Lanes256 a, Lanes256 b) => new(Vector256.Max(a._lo, b._lo), Vector256.Max(a._hi, b._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Round(Lanes256 x) => new(Vector256.Round(x._lo), Vector256.Round(x._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Floor(Lanes256 x) => new(Vector256.Floor(x._lo), Vector256.Floor(x._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Truncate(Lanes256 x) => new(Vector256.Truncate(x._lo), Vector256.Truncate(x._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 IsNaN(Lanes256 x) => new(Vector256.IsNaN(x._lo), Vector256.IsNaN(x._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static bool All(Lanes256 mask) => Vector256.EqualsAll((mask._lo & mask._hi).AsInt64(), Vector256<long>.AllBitsSet);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Exponent(Lanes256 x) => new(Exponent(x._lo), Exponent(x._hi));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes256 Pow2(Lanes256 k) => new(Pow2(k._lo), Pow2(k._hi));


    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector256<double> Exponent(Vector256<double> x) =>
        (Vector256.ShiftRightLogical(x.AsInt64(), 52) & Vector256.Create(0x7ffL) | Vector256.Create(LaneBits.MagicBits)).AsDouble() - Vector256.Create(LaneBits.Magic);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector256<double> Pow2(Vector256<double> k) =>
        Vector256.ShiftLeft((k + Vector256.Create(1023.0 + LaneBits.Magic)).AsInt64(), 52).AsDouble();
}

/// <summary>Eight lanes in four 128-bit registers (NEON on Arm64, SSE on x64 without AVX2): four independent chains.</summary>
internal readonly struct Lanes128 : ILanes<Lanes128>
{
    private readonly Vector128<double> _a;
    private readonly Vector128<double> _b;
    private readonly Vector128<double> _c;
    private readonly Vector128<double> _d;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private Lanes128(Vector128<double> a, Vector128<double> b, Vector128<double> c, Vector128<double> d)
    {
        _a = a;
        _b = b;
        _c = c;
        _d = d;
    }

    public static bool IsHardwareAccelerated => Vector128.IsHardwareAccelerated;

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator +(Lanes128 a, Lanes128 b) => new(a._a + b._a, a._b + b._b, a._c + b._c, a._d + b._d);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator -(Lanes128 a, Lanes128 b) => new(a._a - b._a, a._b - b._b, a._c - b._c, a._d - b._d);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator *(Lanes128 a, Lanes128 b) => new(a._a * b._a, a._b * b._b, a._c * b._c, a._d * b._d);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator /(Lanes128 a, Lanes128 b) => new(a._a / b._a, a._b / b._b, a._c / b._c, a._d / b._d);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator -(Lanes128 a) => new(-a._a, -a._b, -a._c, -a._d);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator &(Lanes128 a, Lanes128 b) => new(a._a & b._a, a._b & b._b, a._c & b._c, a._d & b._d);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator |(Lanes128 a, Lanes128 b) => new(a._a | b._a, a._b | b._b, a._c | b._c, a._d | b._d);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 operator ~(Lanes128 a) => new(~a._a, ~a._b, ~a._c, ~a._d);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Create(double x)
    {
        Vector128<double> v = Vector128.Create(x);
        return new(v, v, v, v);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Load(ref double first) => new(Vector128.LoadUnsafe(ref first), Vector128.LoadUnsafe(ref first, 2), Vector128.LoadUnsafe(ref first, 4), Vector128.LoadUnsafe(ref first, 6));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static void Store(Lanes128 value, ref double first)
    {
        value._a.StoreUnsafe(ref first);
        value._b.StoreUnsafe(ref first, 2);
        value._c.StoreUnsafe(ref first, 4);
        value._d.StoreUnsafe(ref first, 6);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Select(Lanes128 mask, Lanes128 whenTrue, Lanes128 whenFalse) =>
        new(Vector128.ConditionalSelect(mask._a, whenTrue._a, whenFalse._a), Vector128.ConditionalSelect(mask._b, whenTrue._b, whenFalse._b), Vector128.ConditionalSelect(mask._c, whenTrue._c, whenFalse._c), Vector128.ConditionalSelect(mask._d, whenTrue._d, whenFalse._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Equal(Lanes128 a, Lanes128 b) => new(Vector128.Equals(a._a, b._a), Vector128.Equals(a._b, b._b), Vector128.Equals(a._c, b._c), Vector128.Equals(a._d, b._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Less(Lanes128 a, Lanes128 b) => new(Vector128.LessThan(a._a, b._a), Vector128.LessThan(a._b, b._b), Vector128.LessThan(a._c, b._c), Vector128.LessThan(a._d, b._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 LessOrEqual(Lanes128 a, Lanes128 b) => new(Vector128.LessThanOrEqual(a._a, b._a), Vector128.LessThanOrEqual(a._b, b._b), Vector128.LessThanOrEqual(a._c, b._c), Vector128.LessThanOrEqual(a._d, b._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Greater(Lanes128 a, Lanes128 b) => new(Vector128.GreaterThan(a._a, b._a), Vector128.GreaterThan(a._b, b._b), Vector128.GreaterThan(a._c, b._c), Vector128.GreaterThan(a._d, b._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Abs(Lanes128 x) => new(Vector128.Abs(x._a), Vector128.Abs(x._b), Vector128.Abs(x._c), Vector128.Abs(x._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Max(Lanes128 a, Lanes128 b) => new(Vector128.Max(a._a, b._a), Vector128.Max(a._b, b._b), Vector128.Max(a._c, b._c), Vector128.Max(a._d, b._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Round(Lanes128 x) => new(Vector128.Round(x._a), Vector128.Round(x._b), Vector128.Round(x._c), Vector128.Round(x._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Floor(Lanes128 x) => new(Vector128.Floor(x._a), Vector128.Floor(x._b), Vector128.Floor(x._c), Vector128.Floor(x._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Truncate(Lanes128 x) => new(Vector128.Truncate(x._a), Vector128.Truncate(x._b), Vector128.Truncate(x._c), Vector128.Truncate(x._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 IsNaN(Lanes128 x) => new(Vector128.IsNaN(x._a), Vector128.IsNaN(x._b), Vector128.IsNaN(x._c), Vector128.IsNaN(x._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static bool All(Lanes128 mask) => Vector128.EqualsAll((mask._a & mask._b & mask._c & mask._d).AsInt64(), Vector128<long>.AllBitsSet);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Exponent(Lanes128 x) => new(Exponent(x._a), Exponent(x._b), Exponent(x._c), Exponent(x._d));

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Lanes128 Pow2(Lanes128 k) => new(Pow2(k._a), Pow2(k._b), Pow2(k._c), Pow2(k._d));


    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector128<double> Exponent(Vector128<double> x) =>
        (Vector128.ShiftRightLogical(x.AsInt64(), 52) & Vector128.Create(0x7ffL) | Vector128.Create(LaneBits.MagicBits)).AsDouble() - Vector128.Create(LaneBits.Magic);

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static Vector128<double> Pow2(Vector128<double> k) =>
        Vector128.ShiftLeft((k + Vector128.Create(1023.0 + LaneBits.Magic)).AsInt64(), 52).AsDouble();
}
