#!/usr/bin/env python3
"""Disc-hit radius error of a GYOTO image against graviray's tolerance-1e-12 rays of the same pixels.

Usage: gyoto_accuracy.py GYOTO.fits GRAVIRAY.jsonl N
GYOTO.fits must hold impact coordinates (gyoto --impact-coords); GRAVIRAY.jsonl is `graviray trace`
output for the N x N pixel centres in compare.sh's order. GYOTO's screen may be flipped or transposed
against Bardeen's (alpha, beta), so the symmetry of the square that matches best is used (printed).
Standard library only: the FITS reader handles the image extensions GYOTO writes (BITPIX -64).
"""
import json
import math
import struct
import sys


def read_fits(path):
    """Returns a list of (header dict, data bytes) for every HDU."""
    data = open(path, "rb").read()
    hdus, pos = [], 0
    while pos < len(data):
        header = {}
        while True:
            block = data[pos:pos + 2880]
            pos += 2880
            done = False
            for k in range(0, 2880, 80):
                card = block[k:k + 80].decode("ascii", "replace")
                key = card[:8].strip()
                if key == "END":
                    done = True
                    break
                if card[8:10] == "= ":
                    value = card[10:].split("/")[0].strip().strip("'").strip()
                    header[key] = value
            if done:
                break
        size = abs(int(header.get("BITPIX", "8"))) // 8
        count = 1
        for axis in range(1, int(header.get("NAXIS", "0")) + 1):
            count *= int(header["NAXIS%d" % axis])
        if int(header.get("NAXIS", "0")) == 0:
            count = 0
        nbytes = count * size
        hdus.append((header, data[pos:pos + nbytes]))
        pos += (nbytes + 2879) // 2880 * 2880
    return hdus


def main():
    fits, jsonl, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    impact = None
    for header, body in read_fits(fits):
        if "Impact" in header.get("EXTNAME", "") or "IMPACT" in header.get("EXTNAME", "").upper():
            impact = (header, body)
    if impact is None:
        sys.exit("no impact-coordinates extension in " + fits)
    header, body = impact
    dims = [int(header["NAXIS%d" % a]) for a in range(1, int(header["NAXIS"]) + 1)]
    values = struct.unpack(">%dd" % (len(body) // 8), body)
    # FITS axis 1 varies fastest: dims = [16, n, n], so coordinate k of pixel (i, j) is values[(j n + i) 16 + k];
    # k = 0..7 are the emitter's (t, r, theta, phi, 4-velocity); a pixel that hit nothing holds DBL_MAX.
    assert dims == [16, n, n], dims
    def gyoto_r(i, j):
        t = values[(j * n + i) * 16]
        r = values[(j * n + i) * 16 + 1]
        return r if math.isfinite(t) and abs(t) < 1e100 and math.isfinite(r) else None

    ours = [json.loads(line) for line in open(jsonl)]
    best = None
    for name, f in [("identity", lambda i, j: (i, j)), ("flip x", lambda i, j: (n - 1 - i, j)),
                    ("flip y", lambda i, j: (i, n - 1 - j)), ("flip both", lambda i, j: (n - 1 - i, n - 1 - j)),
                    ("transpose", lambda i, j: (j, i)), ("transpose flip x", lambda i, j: (n - 1 - j, i)),
                    ("transpose flip y", lambda i, j: (j, n - 1 - i)), ("transpose flip both", lambda i, j: (n - 1 - j, n - 1 - i))]:
        errors, disagree, both = [], 0, 0
        for j in range(n):
            for i in range(n):
                o = ours[j * n + i]
                gi, gj = f(i, j)
                g = gyoto_r(gi, gj)
                ours_disc = o["outcome"] == "disc"
                if ours_disc and g is not None:
                    both += 1
                    errors.append(abs(g - o["r"]) / o["r"])
                elif ours_disc != (g is not None):
                    disagree += 1
        errors.sort()
        score = (disagree, errors[len(errors) // 2] if errors else 1)
        if best is None or score < best[0]:
            best = (score, name, errors, disagree, both)
    _, name, errors, disagree, both = best
    print("orientation: %s; pixels on the disc in both: %d; disagreeing disc/no-disc: %d" % (name, both, disagree))
    if errors:
        print("GYOTO disc radius error against graviray at 1e-12: median %.1e, 99th percentile %.1e, max %.1e"
              % (errors[len(errors) // 2], errors[int(len(errors) * 0.99)], errors[-1]))


if __name__ == "__main__":
    main()
