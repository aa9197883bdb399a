#pragma once
// Randomised quasi-Monte Carlo for the path tracer (docs/global-illumination.md, "Sampling").
//
// Every random decision of a path takes its numbers from a 2-D point of a base-2 (0, 2)-sequence
// (the first two Sobol dimensions: the van der Corput radical inverse and its Pascal-matrix
// partner), one sequence per "dimension pair" of the path (the light sample at depth j, the
// diffuse direction at depth j, …), per pixel and per replicate, randomised two ways:
//
//   - the index is shuffled by a nested permutation (bit i of the index is flipped by a
//     pseudo-random function of the bits above it): the first 2^m indices map onto an aligned
//     block of 2^m indices, and every such block of a (0, 2)-sequence is a (0, m, 2)-net, so
//     the first N = 2^m paths of a pixel stay stratified in each pair, while the pairs
//     of one path are decorrelated (each pair has its own shuffle);
//   - each coordinate is Owen-scrambled (bit i of the value flipped by a pseudo-random function
//     of the bits above it, i.e. a random permutation of every dyadic interval's two halves,
//     nested), then given random bits below 2^−32.
//
// So each point on its own is uniform in [0, 1)² (the estimate of every path is unbiased, as
// with independent random numbers), while the points of one pixel are spread more evenly than
// independent ones (their mean converges faster). The "pseudo-random functions" are integer
// hashes of (seed, pixel, replicate, pair): deterministic, so the same scene and sample count
// give the same image. No Qt, no state; header-only so that tests check it directly.
#include <cstdint>

namespace core::qmc {

/// splitmix64's finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
inline std::uint64_t mix64(std::uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

inline std::uint32_t reverseBits(std::uint32_t x)
{
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
    x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
    return (x >> 16) | (x << 16);
}

/// A nested (Owen-type) permutation of the 32-bit values, drawn by `key`: bit i of the result
/// is bit i of x flipped by a function of the bits of x above i (and of the key) alone.
/// Worked on the reversed value y, where "above" becomes "below": each step below changes
/// bit i of y by a function of the lower bits only (adding a constant: carries come from
/// below; multiplying by an odd number: y + y·(c − 1) with c − 1 even; xor with y times an
/// even number: its bit i depends on bits below i), and each step is a bijection.
/// The permutation above as it acts on the reversed value: bit i of the result is bit i of y
/// flipped by a function of the bits of y below i (and of the key) alone.
inline std::uint32_t permuteReversed(std::uint32_t y, std::uint64_t key)
{
    const auto a = std::uint32_t(key), b = std::uint32_t(key >> 32);
    y += a;
    y ^= y * 0x3C6EF372u;
    y *= b | 1u;
    y ^= y * 0xDAA66D2Eu;
    y ^= y * 0xA54FF53Au;
    y += b;
    return y;
}

inline std::uint32_t nestedPermutation(std::uint32_t x, std::uint64_t key)
{
    return reverseBits(permuteReversed(reverseBits(x), key));
}

/// The second coordinate of the base-2 (0, 2)-sequence (Sobol's second dimension): the index's
/// bits times the upper-triangular Pascal matrix mod 2, v₀ = 2³¹, v_b = v_{b−1} xor (v_{b−1} >> 1).
/// Linear over xor, so it is the xor of four table look-ups, one per byte of the index.
struct SobolSecondTables
{
    std::uint32_t byte[4][256] {};
    /// The same map on reversed bits: rev(sobolSecond(rev(r))), also linear over xor.
    std::uint32_t reversedByte[4][256] {};
    static constexpr std::uint32_t reverse(std::uint32_t x)
    {
        std::uint32_t r = 0;
        for (int b = 0; b < 32; ++b)
            if (x & (1u << b))
                r |= 1u << (31 - b);
        return r;
    }
    constexpr SobolSecondTables()
    {
        std::uint32_t v[32] {};
        v[0] = 0x80000000u;
        for (int b = 1; b < 32; ++b)
            v[b] = v[b - 1] ^ (v[b - 1] >> 1);
        for (int k = 0; k < 4; ++k)
            for (int x = 0; x < 256; ++x)
                for (int b = 0; b < 8; ++b)
                    if (x & (1 << b)) {
                        byte[k][x] ^= v[8 * k + b];
                        // Bit 8k + b of r is bit 31 − 8k − b of the index.
                        reversedByte[k][x] ^= reverse(v[31 - 8 * k - b]);
                    }
    }
};
inline constexpr SobolSecondTables kSobolSecond {};

inline std::uint32_t sobolSecond(std::uint32_t index)
{
    return kSobolSecond.byte[0][index & 0xFFu] ^ kSobolSecond.byte[1][(index >> 8) & 0xFFu] ^
           kSobolSecond.byte[2][(index >> 16) & 0xFFu] ^ kSobolSecond.byte[3][index >> 24];
}

/// rev(sobolSecond(rev(r))).
inline std::uint32_t sobolSecondReversed(std::uint32_t r)
{
    return kSobolSecond.reversedByte[0][r & 0xFFu] ^ kSobolSecond.reversedByte[1][(r >> 8) & 0xFFu] ^
           kSobolSecond.reversedByte[2][(r >> 16) & 0xFFu] ^ kSobolSecond.reversedByte[3][r >> 24];
}

struct Point2
{
    double u, v;
};

/// The unscrambled point `index` of the (0, 2)-sequence, as 32-bit fixed-point coordinates.
inline void sequencePoint(std::uint32_t index, std::uint32_t &x, std::uint32_t &y)
{
    x = reverseBits(index);
    y = sobolSecond(index);
}

/// The keys of one pair's scrambles, from its (already hashed) key: the index is shuffled with
/// the key itself; x, y and the low bits get one multiply by a distinct odd constant each,
/// after folding the high half in, so that they differ in every bit.
struct SubKeys
{
    std::uint64_t x, y, low;
};
inline SubKeys subKeys(std::uint64_t key)
{
    const std::uint64_t f = key ^ (key >> 29);
    return {f * 0x632BE59BD9B4E019ull, f * 0x8CB92BA72F3D8DD7ull, f * 0x2545F4914F6CDD1Dull};
}

/// Point `index` of the randomised sequence keyed by `key` (one key per pixel, replicate and
/// dimension pair): the index shuffled, both coordinates scrambled, then 20 random bits below
/// the 32 of the net (so that u and v are uniform in [0, 1), not on a grid). u, v < 1 exactly.
/// `reversedIndex` is reverseBits(index) (the same for every pair of a path: computed once).
inline Point2 scrambledPointReversed(std::uint32_t reversedIndex, std::uint64_t key)
{
    const SubKeys k = subKeys(key);
    // With s = nestedPermutation(index) = rev(r), r = permuteReversed(rev(index)): the point
    // (rev(s), sobolSecond(s)) scrambled is x = rev(permuteReversed(s)) and
    // y = rev(permuteReversed(rev(sobolSecond(s)))) = rev(permuteReversed(sobolSecondReversed(r))).
    const std::uint32_t r = permuteReversed(reversedIndex, key);
    const std::uint32_t x = reverseBits(permuteReversed(reverseBits(r), k.x));
    const std::uint32_t y = reverseBits(permuteReversed(sobolSecondReversed(r), k.y));
    constexpr double kBelow = 0x1.0p-20;
    const double fu = double(k.low >> 44) * kBelow, fv = double((k.low >> 8) & 0xFFFFFu) * kBelow;
    return {(double(x) + fu) * 0x1.0p-32, (double(y) + fv) * 0x1.0p-32};
}

inline Point2 scrambledPoint(std::uint32_t index, std::uint64_t key)
{
    return scrambledPointReversed(reverseBits(index), key);
}

/// The key of dimension pair `pair` of one path stream (pixel and replicate folded into `stream`).
inline std::uint64_t pairKey(std::uint64_t stream, std::uint32_t pair)
{
    return mix64(stream + 0x9E3779B97F4A7C15ull * (std::uint64_t(pair) + 1));
}

}  // namespace core::qmc
