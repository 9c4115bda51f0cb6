/*
 * mem_bits.h — small integer helpers shared by the memsim modules.
 */
#ifndef MEM_BITS_H
#define MEM_BITS_H

#include <stdbool.h>
#include <stdint.h>

/* For the few hot helpers the compiler would otherwise keep out of line. */
/* And a cold path kept out of its hot caller (whose frame it would bloat). */
#if defined(__GNUC__)
#define MEM_HOT_INLINE inline __attribute__((always_inline))
#define MEM_NOINLINE __attribute__((noinline))
#else
#define MEM_HOT_INLINE inline
#define MEM_NOINLINE
#endif

static inline bool mem_is_pow2(uint64_t v)
{
	return v && !(v & (v - 1));
}

/* floor(log2(v)) for v >= 1; 0 for v = 0. */
static inline uint32_t mem_log2(uint64_t v)
{
	uint32_t n = 0;
	while (v > 1) {
		v >>= 1;
		n++;
	}
	return n;
}

static inline uint64_t mem_ceil_div(uint64_t a, uint64_t b)
{
	return (a + b - 1) / b;
}

static inline uint64_t mem_next_pow2(uint64_t v)
{
	uint64_t p = 1;
	while (p < v)
		p <<= 1;
	return p;
}

#endif
