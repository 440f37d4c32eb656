using System.Runtime.CompilerServices;

namespace GraviRayTrace.Numerics;

/// <summary>
/// The packet forms of <see cref="DetMath.SinCos(double)"/> and <see cref="DetMath.InverseFifthRootFixed(double)"/>:
/// every lane gets the scalar function's bits. At one lane (<see cref="Lane1"/>) they are the scalar functions, side
/// by side with the packet form as TensorPrimitives keeps an operator's two forms.
/// </summary>
/// <remarks>
/// The same operations in the same order on each lane (IEEE addition, multiplication and division round the same
/// in a vector register as in a scalar one, and no multiply-add is fused on either path). The scalar code's two
/// sides of pi/4 share one formula (the small side is the reduced one with n = 0), so every lane takes the reduced
/// side, and only the tiny and the unreducible cases are selections. A test compares the bits on every range the
/// scalar code distinguishes.
/// </remarks>
public static partial class DetMath
{
    /// <summary>Sine and cosine of each lane, bit for bit <see cref="SinCos(double)"/>.</summary>
    /// <typeparam name="TLanes">The register width.</typeparam>
    /// <param name="x">Radians.</param>
    /// <param name="sin">The sine of each lane.</param>
    /// <param name="cos">The cosine of each lane.</param>
    /// <remarks>
    /// The lanes go in and out by reference: a struct passed by value is copied into the call's arguments in 16- or
    /// 32-byte pieces, and the callee's 64-byte loads of those pieces cannot be forwarded from the stores, so each
    /// waited for the stores to retire, on the sine's chain of dependent operations.
    /// </remarks>
    [MethodImpl(MethodImplOptions.NoInlining)]
    internal static void SinCos<TLanes>(in TLanes x, out TLanes sin, out TLanes cos)
        where TLanes : struct, ILanes<TLanes> =>
        SinCosInline(x, out sin, out cos);

    /// <summary>
    /// <see cref="SinCos{TLanes}(in TLanes, out TLanes, out TLanes)"/> inlined into its caller: for the right-hand
    /// side in two 512-bit registers, six evaluations a step, where the calls' own work (the masks kept across them,
    /// which the callee's registers clobber, and the loads of results) held rays 1.05 to 1.08 times back. A caller with
    /// more lane work of its own, or more registers a lane operation, takes the call instead: inlined there, the sine
    /// used up the JIT's inlining budget and the caller's own lane operations became calls (half the speed).
    /// </summary>
    /// <typeparam name="TLanes">The register width.</typeparam>
    /// <param name="x">Radians.</param>
    /// <param name="sin">The sine of each lane.</param>
    /// <param name="cos">The cosine of each lane.</param>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    internal static void SinCosInline<TLanes>(in TLanes x, out TLanes sin, out TLanes cos)
        where TLanes : struct, ILanes<TLanes>
    {
        if (typeof(TLanes) == typeof(Lane1))
        {
            SinCosOneLane(x, out sin, out cos);
            return;
        }

        TLanes ax = TLanes.Abs(x);
        TLanes tiny = TLanes.Less(ax, TLanes.Create(7.450580596923828e-9));
        TLanes reducible = TLanes.Less(ax, TLanes.Create(MaxReducible));

        // One side for every lane: the scalar code's |x| <= pi/4 branch is the reduced side with n = 0 (y0 = x,
        // y1 = 0 exactly), so the reduction gives those lanes its bits too.
        TLanes sinReduced, cosReduced;
        if (typeof(TLanes) == typeof(Lanes128))
        {
            // Eight registers a lane operation: inlined here the reduction used up the JIT's inlining budget.
            SinCosReducedCall(x, out sinReduced, out cosReduced);
        }
        else
        {
            SinCosReduced(x, out sinReduced, out cosReduced);
        }

        TLanes nan = TLanes.Create(double.NaN);
        sin = TLanes.Select(reducible, TLanes.Select(tiny, x, sinReduced), nan);
        cos = TLanes.Select(reducible, TLanes.Select(tiny, TLanes.Create(1), cosReduced), nan);
    }

    /// <summary>
    /// One lane's sine and cosine: the scalar function itself (its branches cost one lane nothing, the selections do).
    /// A caller at one lane calls this directly where inlining matters: the packet form's IL, though dead for one lane,
    /// counts against the JIT's inlining budget of its caller.
    /// </summary>
    /// <typeparam name="TLanes">The lanes: <see cref="Lane1"/>.</typeparam>
    /// <param name="x">Radians.</param>
    /// <param name="sin">The sine.</param>
    /// <param name="cos">The cosine.</param>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    internal static void SinCosOneLane<TLanes>(in TLanes x, out TLanes sin, out TLanes cos)
        where TLanes : struct, ILanes<TLanes>
    {
        (double s, double c) = SinCos(Unsafe.BitCast<TLanes, Lane1>(x).Value);
        sin = Unsafe.BitCast<Lane1, TLanes>(s);
        cos = Unsafe.BitCast<Lane1, TLanes>(c);
    }

    /// <summary><see cref="SinCosReduced{TLanes}(in TLanes, out TLanes, out TLanes)"/> as a call of its own.</summary>
    [MethodImpl(MethodImplOptions.NoInlining)]
    private static void SinCosReducedCall<TLanes>(in TLanes x, out TLanes sin, out TLanes cos)
        where TLanes : struct, ILanes<TLanes> =>
        SinCosReduced(x, out sin, out cos);

    /// <summary>
    /// The reduced side: x = n pi/2 + (y0 + y1), then the kernels and the quadrant's swap. The quadrant is n mod 4 (the
    /// scalar code's (long)n &amp; 3), here n - 4 floor(n / 4): every step exact for the whole numbers n can be.
    /// </summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static void SinCosReduced<TLanes>(in TLanes x, out TLanes sin, out TLanes cos)
        where TLanes : struct, ILanes<TLanes>
    {
        TLanes fn = TLanes.Round(x * TLanes.Create(InvPio2));
        (TLanes y0, TLanes y1) = Reduce(x, fn);
        TLanes s = KernelSin(y0, y1);
        TLanes c = KernelCos(y0, y1);
        TLanes quadrant = fn - (TLanes.Create(4) * TLanes.Floor(fn * TLanes.Create(0.25)));
        TLanes q1 = TLanes.Equal(quadrant, TLanes.Create(1));
        TLanes q2 = TLanes.Equal(quadrant, TLanes.Create(2));
        TLanes q3 = TLanes.Equal(quadrant, TLanes.Create(3));
        sin = TLanes.Select(q1, c, TLanes.Select(q2, -s, TLanes.Select(q3, -c, s)));
        cos = TLanes.Select(q1, -s, TLanes.Select(q2, -c, TLanes.Select(q3, s, c)));
    }

    /// <summary><see cref="InverseFifthRootFixed(double)"/> per lane, bit for bit.</summary>
    /// <typeparam name="TLanes">The register width.</typeparam>
    /// <param name="x">Numbers from 2^-1000 to 2^1000.</param>
    /// <returns>x^(-1/5) per lane.</returns>
    internal static TLanes InverseFifthRootFixed<TLanes>(TLanes x)
        where TLanes : struct, ILanes<TLanes>
    {
        if (typeof(TLanes) == typeof(Lane1))
        {
            return Unsafe.BitCast<Lane1, TLanes>(InverseFifthRootFixed(Unsafe.BitCast<TLanes, Lane1>(x).Value));
        }

        // -ilogb(x) from the exponent bits (exact whole numbers in doubles); 2^-e x and 2^q are exact, as ScaleB's.
        TLanes negE = TLanes.Create(1023) - TLanes.Exponent(x);
        TLanes q = TLanes.Floor(negE * TLanes.Create(0.2));
        TLanes r = negE - (TLanes.Create(5) * q);
        TLanes m = x * TLanes.Pow2(negE);
        TLanes factor = TLanes.Select(
            TLanes.Equal(r, TLanes.Create(1)),
            TLanes.Create(FifthRoot2),
            TLanes.Select(TLanes.Equal(r, TLanes.Create(2)), TLanes.Create(FifthRoot4), TLanes.Select(TLanes.Equal(r, TLanes.Create(3)), TLanes.Create(FifthRoot8), TLanes.Select(TLanes.Equal(r, TLanes.Create(4)), TLanes.Create(FifthRoot16), TLanes.Create(1)))));
        TLanes z = (TLanes.Pow2(q) * factor) * (TLanes.Create(Start0) + (m * (TLanes.Create(Start1) + (m * TLanes.Create(Start2)))));
        for (int i = 0; i < 3; i++)
        {
            TLanes z2 = z * z;
            z += (z * TLanes.Create(0.2)) * (TLanes.Create(1) - (x * ((z2 * z2) * z)));
        }

        return z;
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static TLanes KernelSin<TLanes>(TLanes x, TLanes y)
        where TLanes : struct, ILanes<TLanes>
    {
        TLanes z = x * x;
        TLanes v = z * x;
        TLanes r = TLanes.Create(S2) + (z * (TLanes.Create(S3) + (z * (TLanes.Create(S4) + (z * (TLanes.Create(S5) + (z * TLanes.Create(S6))))))));
        return x - (((z * ((TLanes.Create(0.5) * y) - (v * r))) - y) - (v * TLanes.Create(S1)));
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static TLanes KernelCos<TLanes>(TLanes x, TLanes y)
        where TLanes : struct, ILanes<TLanes>
    {
        TLanes z = x * x;
        TLanes w = z * z;
        TLanes r = (z * (TLanes.Create(C1) + (z * (TLanes.Create(C2) + (z * TLanes.Create(C3)))))) + (w * w * (TLanes.Create(C4) + (z * (TLanes.Create(C5) + (z * TLanes.Create(C6))))));
        TLanes hz = TLanes.Create(0.5) * z;
        TLanes one = TLanes.Create(1);
        w = one - hz;
        return w + (((one - w) - hz) + ((z * r) - (x * y)));
    }

    /// <summary>The scalar Reduce's three refinements, each lane taking the one its cancellation calls for.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private static (TLanes Y0, TLanes Y1) Reduce<TLanes>(TLanes x, TLanes fn)
        where TLanes : struct, ILanes<TLanes>
    {
        TLanes r = x - (fn * TLanes.Create(Pio2A));
        TLanes w = fn * TLanes.Create(Pio2AT);
        TLanes y0 = r - w;
        TLanes j = TLanes.Exponent(x);

        // The second and third refinements only where a lane's cancellation calls for them (rare: x within about
        // 2^-16 of a multiple of pi/2), as the scalar code's branches.
        TLanes second = TLanes.Greater(j - TLanes.Exponent(y0), TLanes.Create(16));
        if (!TLanes.All(~second))
        {
            TLanes t = r;
            TLanes w2 = fn * TLanes.Create(Pio2B);
            TLanes r2 = t - w2;
            w2 = (fn * TLanes.Create(Pio2BT)) - ((t - r2) - w2);
            TLanes y02 = r2 - w2;

            t = r2;
            TLanes w3 = fn * TLanes.Create(Pio2C);
            TLanes r3 = t - w3;
            w3 = (fn * TLanes.Create(Pio2CT)) - ((t - r3) - w3);
            TLanes y03 = r3 - w3;

            // The exponents' differences are whole numbers below 2048, exact in doubles.
            TLanes third = second & TLanes.Greater(j - TLanes.Exponent(y02), TLanes.Create(49));
            r = TLanes.Select(third, r3, TLanes.Select(second, r2, r));
            w = TLanes.Select(third, w3, TLanes.Select(second, w2, w));
            y0 = TLanes.Select(third, y03, TLanes.Select(second, y02, y0));
        }

        return (y0, (r - y0) - w);
    }
}
