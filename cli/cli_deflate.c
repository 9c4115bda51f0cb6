/* cli_deflate.c — DEFLATE compression (cli_deflate.h; RFC 1951). */
#include "cli_deflate.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#define WSIZE 32768u                 /* the window (RFC 1951's largest distance) */
#define WMASK (WSIZE - 1)
#define BUF (2 * WSIZE)              /* history + new input */
#define MIN_MATCH 3
#define MAX_MATCH 258
#define LOOKAHEAD (MAX_MATCH + MIN_MATCH + 1)
#define HASH_BITS 15
#define HASH_SIZE (1u << HASH_BITS)
#define NIL (-1)
#define MAX_CHAIN 128                /* candidates tried per position (zlib's level 6) */
#define GOOD_LAZY 32                 /* a match this long is taken without a lazy look */
#define SYM_MAX 16384                /* symbols per block */
#define L_CODES 286                  /* literal/length codes (257 + 29 lengths) */
#define D_CODES 30
#define BL_CODES 19

struct sym {
	uint16_t lit;                /* literal byte, or 256 + length - 3 for a match */
	uint16_t dist;               /* 0 for a literal */
};

struct cli_deflate {
	cli_deflate_out_fn out;
	void *ctx;
	uint8_t buf[BUF];
	int32_t head[HASH_SIZE];
	int32_t prev[WSIZE];
	uint32_t end;                /* bytes in buf */
	uint32_t pos;                /* next byte to code */
	uint32_t ins;                /* next position to enter into the hash chains */
	struct sym sym[SYM_MAX];
	uint32_t n_sym;
	uint64_t bits;               /* output bit buffer, LSB first */
	unsigned n_bits;
	uint8_t obuf[8192];
	size_t n_out;
	bool failed;
};

/* Length codes 257..285 and distance codes 0..29 (RFC 1951 3.2.5). */
static const uint16_t len_base[29] = { 3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31,
				       35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258 };
static const uint8_t len_extra[29] = { 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2,
				       3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0 };
static const uint16_t dist_base[30] = { 1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129,
					193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097,
					6145, 8193, 12289, 16385, 24577 };
static const uint8_t dist_extra[30] = { 0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7,
					8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13 };
/* the order code-length code lengths are sent in (3.2.7) */
static const uint8_t bl_order[BL_CODES] = { 16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13,
					    2, 14, 1, 15 };

static unsigned len_code(unsigned len)
{
	unsigned c = 0;
	while (c < 28 && len_base[c + 1] <= len)
		c++;
	return c;
}

static unsigned dist_code(unsigned d)
{
	unsigned lo = 0, hi = 29;
	while (lo < hi) {   /* the last code whose base <= d */
		unsigned mid = (lo + hi + 1) / 2;
		if (dist_base[mid] <= d)
			lo = mid;
		else
			hi = mid - 1;
	}
	return lo;
}

/* --- output bits ---------------------------------------------------------- */

static void flush_out(struct cli_deflate *d)
{
	if (d->n_out && !d->failed && d->out(d->ctx, d->obuf, d->n_out) < 0)
		d->failed = true;
	d->n_out = 0;
}

static void put_bits(struct cli_deflate *d, uint32_t v, unsigned n)
{
	d->bits |= (uint64_t)v << d->n_bits;
	d->n_bits += n;
	while (d->n_bits >= 8) {
		d->obuf[d->n_out++] = (uint8_t)d->bits;
		d->bits >>= 8;
		d->n_bits -= 8;
		if (d->n_out == sizeof(d->obuf))
			flush_out(d);
	}
}

/* --- Huffman codes ------------------------------------------------------------ */

/*
 * Code lengths for freq[0..n) limited to max_len bits: the Huffman tree's
 * depths (a heap of nodes), and while the deepest exceeds the limit, the
 * frequencies are flattened (f -> (f + 1) / 2 for the used ones) and the tree
 * rebuilt: a little less than optimal in the rare block that needs it, and
 * always a complete code. At least two codes get a length when any is used
 * (a single used symbol gets a partner), so every code is complete.
 */
static void build_lengths(const uint32_t *freq_in, unsigned n, unsigned max_len, uint8_t *len)
{
	uint32_t freq[L_CODES];
	unsigned used = 0;
	for (unsigned i = 0; i < n; i++) {
		freq[i] = freq_in[i];
		used += freq[i] != 0;
	}
	memset(len, 0, n);
	if (used == 0)
		return;
	if (used == 1) {
		unsigned a = 0;
		while (!freq[a])
			a++;
		len[a] = 1;
		len[a ? 0 : 1] = 1;
		return;
	}
	for (;;) {
		/* nodes: leaves 0..n-1, internal n.. ; heap of node ids by weight */
		uint64_t w[2 * L_CODES];
		int parent[2 * L_CODES];
		unsigned heap[2 * L_CODES], hn = 0, nodes = n;
		for (unsigned i = 0; i < n; i++) {
			w[i] = freq[i];
			parent[i] = -1;
			if (!freq[i])
				continue;
			/* insert: weight, then id for determinism */
			unsigned k = hn++;
			heap[k] = i;
			while (k && (w[heap[(k - 1) / 2]] > w[heap[k]] ||
				     (w[heap[(k - 1) / 2]] == w[heap[k]] && heap[(k - 1) / 2] > heap[k]))) {
				unsigned t = heap[k];
				heap[k] = heap[(k - 1) / 2];
				heap[(k - 1) / 2] = t;
				k = (k - 1) / 2;
			}
		}
		while (hn > 1) {
			unsigned pick[2];
			for (int m = 0; m < 2; m++) {
				pick[m] = heap[0];
				heap[0] = heap[--hn];
				unsigned k = 0;
				for (;;) {
					unsigned l = 2 * k + 1, r = l + 1, s = k;
					if (l < hn && (w[heap[l]] < w[heap[s]] ||
						       (w[heap[l]] == w[heap[s]] && heap[l] < heap[s])))
						s = l;
					if (r < hn && (w[heap[r]] < w[heap[s]] ||
						       (w[heap[r]] == w[heap[s]] && heap[r] < heap[s])))
						s = r;
					if (s == k)
						break;
					unsigned t = heap[k];
					heap[k] = heap[s];
					heap[s] = t;
					k = s;
				}
			}
			unsigned id = nodes++;
			w[id] = w[pick[0]] + w[pick[1]];
			parent[id] = -1;
			parent[pick[0]] = parent[pick[1]] = (int)id;
			unsigned k = hn++;
			heap[k] = id;
			while (k && (w[heap[(k - 1) / 2]] > w[heap[k]] ||
				     (w[heap[(k - 1) / 2]] == w[heap[k]] && heap[(k - 1) / 2] > heap[k]))) {
				unsigned t = heap[k];
				heap[k] = heap[(k - 1) / 2];
				heap[(k - 1) / 2] = t;
				k = (k - 1) / 2;
			}
		}
		unsigned deepest = 0;
		for (unsigned i = 0; i < n; i++) {
			if (!freq[i])
				continue;
			unsigned depth = 0;
			for (int p = parent[i]; p >= 0; p = parent[p])
				depth++;
			len[i] = (uint8_t)depth;
			deepest = depth > deepest ? depth : deepest;
		}
		if (deepest <= max_len)
			return;
		for (unsigned i = 0; i < n; i++)
			if (freq[i])
				freq[i] = (freq[i] + 1) / 2;
	}
}

/* Canonical codes (3.2.2), bit-reversed for LSB-first output. */
static void build_codes(const uint8_t *len, unsigned n, uint16_t *code)
{
	unsigned count[16] = { 0 }, next[16];
	for (unsigned i = 0; i < n; i++)
		count[len[i]]++;
	count[0] = 0;
	unsigned c = 0;
	for (unsigned b = 1; b < 16; b++) {
		c = (c + count[b - 1]) << 1;
		next[b] = c;
	}
	for (unsigned i = 0; i < n; i++) {
		if (!len[i]) {
			code[i] = 0;
			continue;
		}
		unsigned v = next[len[i]]++, r = 0;
		for (unsigned b = 0; b < len[i]; b++)
			r |= ((v >> b) & 1u) << (len[i] - 1 - b);
		code[i] = (uint16_t)r;
	}
}

/* --- blocks ------------------------------------------------------------------------ */

/* The code lengths of both trees, run-length coded with 16, 17, 18 (3.2.7):
 * rle[] holds symbols, extra[] their extra-bit values. */
static unsigned rle_lengths(const uint8_t *lens, unsigned n, uint8_t *rle, uint8_t *extra)
{
	unsigned m = 0;
	for (unsigned i = 0; i < n;) {
		unsigned run = 1;
		while (i + run < n && lens[i + run] == lens[i])
			run++;
		if (lens[i] == 0 && run >= 3) {
			unsigned k = run > 138 ? 138 : run;
			if (k >= 11) {
				rle[m] = 18;
				extra[m++] = (uint8_t)(k - 11);
			} else {
				rle[m] = 17;
				extra[m++] = (uint8_t)(k - 3);
			}
			i += k;
		} else if (lens[i] != 0 && run >= 4) {
			rle[m] = lens[i];
			extra[m++] = 0;
			unsigned k = run - 1 > 6 ? 6 : run - 1;
			rle[m] = 16;
			extra[m++] = (uint8_t)(k - 3);
			i += 1 + k;
		} else {
			rle[m] = lens[i];
			extra[m++] = 0;
			i++;
		}
	}
	return m;
}

static void emit_block(struct cli_deflate *d, bool last)
{
	uint32_t lf[L_CODES] = { 0 }, df[D_CODES] = { 0 }, bf[BL_CODES] = { 0 };
	for (uint32_t i = 0; i < d->n_sym; i++) {
		const struct sym *s = &d->sym[i];
		if (s->dist) {
			lf[257 + len_code(s->lit - 256 + 3)]++;
			df[dist_code(s->dist)]++;
		} else {
			lf[s->lit]++;
		}
	}
	lf[256] = 1;
	uint8_t ll[L_CODES], dl[D_CODES], bl[BL_CODES];
	build_lengths(lf, L_CODES, 15, ll);
	build_lengths(df, D_CODES, 15, dl);
	unsigned any = 0;
	for (unsigned k = 0; k < D_CODES; k++)
		any |= dl[k];
	if (!any)   /* no distance used: a complete code of two anyway */
		dl[0] = dl[1] = 1;
	unsigned hlit = L_CODES, hdist = D_CODES;
	while (hlit > 257 && !ll[hlit - 1])
		hlit--;
	while (hdist > 1 && !dl[hdist - 1])
		hdist--;
	uint8_t all[L_CODES + D_CODES], rle[L_CODES + D_CODES], ex[L_CODES + D_CODES];
	memcpy(all, ll, hlit);
	memcpy(all + hlit, dl, hdist);
	unsigned nr = rle_lengths(all, hlit + hdist, rle, ex);
	for (unsigned i = 0; i < nr; i++)
		bf[rle[i]]++;
	build_lengths(bf, BL_CODES, 7, bl);
	unsigned hclen = BL_CODES;
	while (hclen > 4 && !bl[bl_order[hclen - 1]])
		hclen--;
	uint16_t lc[L_CODES], dc[D_CODES], bc[BL_CODES];
	build_codes(ll, L_CODES, lc);
	build_codes(dl, D_CODES, dc);
	build_codes(bl, BL_CODES, bc);
	put_bits(d, last ? 1 : 0, 1);
	put_bits(d, 2, 2);   /* dynamic Huffman */
	put_bits(d, hlit - 257, 5);
	put_bits(d, hdist - 1, 5);
	put_bits(d, hclen - 4, 4);
	for (unsigned i = 0; i < hclen; i++)
		put_bits(d, bl[bl_order[i]], 3);
	for (unsigned i = 0; i < nr; i++) {
		put_bits(d, bc[rle[i]], bl[rle[i]]);
		if (rle[i] == 16)
			put_bits(d, ex[i], 2);
		else if (rle[i] == 17)
			put_bits(d, ex[i], 3);
		else if (rle[i] == 18)
			put_bits(d, ex[i], 7);
	}
	for (uint32_t i = 0; i < d->n_sym; i++) {
		const struct sym *s = &d->sym[i];
		if (!s->dist) {
			put_bits(d, lc[s->lit], ll[s->lit]);
			continue;
		}
		unsigned len = s->lit - 256 + 3, c = len_code(len);
		put_bits(d, lc[257 + c], ll[257 + c]);
		if (len_extra[c])
			put_bits(d, len - len_base[c], len_extra[c]);
		unsigned dcode = dist_code(s->dist);
		put_bits(d, dc[dcode], dl[dcode]);
		if (dist_extra[dcode])
			put_bits(d, s->dist - dist_base[dcode], dist_extra[dcode]);
	}
	put_bits(d, lc[256], ll[256]);
	d->n_sym = 0;
}

/* --- LZ77 ------------------------------------------------------------------------------ */

static inline uint32_t hash3(const uint8_t *p)
{
	return ((uint32_t)p[0] << 16 | (uint32_t)p[1] << 8 | p[2]) * 2654435761u >> (32 - HASH_BITS);
}

static inline void insert(struct cli_deflate *d, uint32_t p)
{
	uint32_t h = hash3(d->buf + p);
	d->prev[p & WMASK] = d->head[h];
	d->head[h] = (int32_t)p;
}

/* Enters positions up to p (inclusive) that have three bytes after them. */
static inline void insert_upto(struct cli_deflate *d, uint32_t p)
{
	while (d->ins <= p && d->ins + MIN_MATCH <= d->end)
		insert(d, d->ins++);
	if (d->ins <= p)
		d->ins = p + 1;
}

/* The longest match for position p among the chain (before p is entered). */
static unsigned find_match(const struct cli_deflate *d, uint32_t p, unsigned *dist)
{
	unsigned avail = d->end - p, best = 0;
	if (avail < MIN_MATCH)
		return 0;
	unsigned maxl = avail < MAX_MATCH ? avail : MAX_MATCH;
	int32_t c = d->head[hash3(d->buf + p)];
	const uint8_t *s = d->buf + p;
	for (unsigned chain = 0; c != NIL && chain < MAX_CHAIN; chain++) {
		uint32_t q = (uint32_t)c;
		if (p - q > WSIZE - 1 || q >= p)
			break;
		const uint8_t *t = d->buf + q;
		if (t[best] == s[best] && t[0] == s[0] && t[1] == s[1]) {
			unsigned l = 2;
			while (l < maxl && t[l] == s[l])
				l++;
			if (l > best) {
				best = l;
				*dist = p - q;
				if (l == maxl)
					break;
			}
		}
		c = d->prev[q & WMASK];
	}
	return best >= MIN_MATCH ? best : 0;
}

static void add_sym(struct cli_deflate *d, unsigned lit, unsigned dist)
{
	d->sym[d->n_sym++] = (struct sym){ (uint16_t)lit, (uint16_t)dist };
	if (d->n_sym == SYM_MAX)
		emit_block(d, false);
}

/* Codes input up to `limit` (positions whose matches are fully known). */
static void compress_to(struct cli_deflate *d, uint32_t limit)
{
	while (d->pos < limit) {
		uint32_t p = d->pos;
		if (p)
			insert_upto(d, p - 1);
		unsigned dist = 0, len = find_match(d, p, &dist);
		if (len && len < GOOD_LAZY && p + 1 < limit) {
			insert_upto(d, p);
			unsigned d2 = 0, l2 = find_match(d, p + 1, &d2);
			if (l2 > len) {
				add_sym(d, d->buf[p], 0);
				d->pos = p + 1;
				continue;
			}
		}
		if (len) {
			add_sym(d, 256 + len - MIN_MATCH, dist);
			d->pos = p + len;
		} else {
			add_sym(d, d->buf[p], 0);
			d->pos = p + 1;
		}
	}
}

/* Moves the window down by WSIZE once the coding position is past it. */
static void slide(struct cli_deflate *d)
{
	memmove(d->buf, d->buf + WSIZE, d->end - WSIZE);
	d->end -= WSIZE;
	d->pos -= WSIZE;
	d->ins = d->ins > WSIZE ? d->ins - WSIZE : 0;
	for (unsigned i = 0; i < HASH_SIZE; i++)
		d->head[i] = d->head[i] >= (int32_t)WSIZE ? d->head[i] - (int32_t)WSIZE : NIL;
	for (unsigned i = 0; i < WSIZE; i++)
		d->prev[i] = d->prev[i] >= (int32_t)WSIZE ? d->prev[i] - (int32_t)WSIZE : NIL;
}

struct cli_deflate *cli_deflate_create(cli_deflate_out_fn out, void *ctx)
{
	struct cli_deflate *d = malloc(sizeof(*d));
	if (!d)
		return NULL;
	memset(d, 0, offsetof(struct cli_deflate, buf));
	d->out = out;
	d->ctx = ctx;
	d->end = d->pos = d->ins = 0;
	d->n_sym = 0;
	d->bits = 0;
	d->n_bits = 0;
	d->n_out = 0;
	d->failed = false;
	for (unsigned i = 0; i < HASH_SIZE; i++)
		d->head[i] = NIL;
	for (unsigned i = 0; i < WSIZE; i++)
		d->prev[i] = NIL;
	return d;
}

int cli_deflate_write(struct cli_deflate *d, const uint8_t *p, size_t n)
{
	while (n) {
		if (d->end == BUF) {
			/* code all but a match's lookahead, then keep 32 KB of history */
			compress_to(d, d->end - LOOKAHEAD);
			if (d->pos >= WSIZE)
				slide(d);
		}
		size_t k = BUF - d->end < n ? BUF - d->end : n;
		memcpy(d->buf + d->end, p, k);
		d->end += (uint32_t)k;
		p += k;
		n -= k;
	}
	return d->failed ? -1 : 0;
}

int cli_deflate_finish(struct cli_deflate *d)
{
	compress_to(d, d->end);
	emit_block(d, true);
	if (d->n_bits)
		put_bits(d, 0, 8 - d->n_bits);   /* to a byte boundary */
	flush_out(d);
	return d->failed ? -1 : 0;
}

void cli_deflate_destroy(struct cli_deflate *d)
{
	free(d);
}
