/*
 * trace_din.h — a streaming reader of Dinero IV din traces, and tmusim's
 * compact binary form of the same records (`tmusim cachesim`).
 *
 * Formats read (docs/memory.md, "Replaying a din trace: tmusim cachesim"):
 *   D   Dinero IV's extended din: "LABEL ADDRESS SIZE" per line, LABEL one
 *       of r w i m c v (read, write, instruction fetch, misc, copy-back,
 *       invalidate), ADDRESS and SIZE hexadecimal with an optional 0x;
 *       fields separated by spaces or tabs, anything after the third ignored.
 *   d   Dinero III's traditional din: "LABEL ADDRESS" with LABEL 0..5 in the
 *       same order; the address rounded down to a multiple of 4 and the size
 *       4, as Dinero IV reads it; anything after the second field ignored.
 *   binary  tmusim's compact form (TRACE_DIN_MAGIC, below), recognised by
 *       its first 8 bytes whatever the text format asked for.
 * Every record is returned as it is written; what a read-only cache model
 * makes of writes and invalidations is the caller's decision. Errors name
 * the file and line (text) or byte offset (binary). Memory: one 64 KB
 * buffer, whatever the trace's length.
 *
 * The binary form: the 8 bytes "TMUSDIN1", then one record after another:
 *   head  a variable-length integer whose first byte holds 3 flag bits
 *         (bits 0-1: label, 0 read, 1 ifetch, 2 misc, 3 copy-back; bit 2:
 *         same size as the previous record) and the low 4 bits of V in bits
 *         3-6, bit 7 = more bytes follow, each with 7 more bits of V (low
 *         first, at most 10 bytes); V = zigzag(address - previous address),
 *         zigzag(d) = (d << 1) ^ (d >> 63) on 64 bits, the first previous
 *         address 0;
 *   size  when bit 2 is clear: the size, LEB128 (7 bits a byte, low first).
 * An unsectored L1 stream of 64 B lines is 2 bytes a record (about 12 as
 * text). Writes and invalidations have no code: they are refused before
 * conversion.
 */
#ifndef TRACE_DIN_H
#define TRACE_DIN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

enum trace_din_label {
	TRACE_DIN_READ,
	TRACE_DIN_WRITE,
	TRACE_DIN_IFETCH,
	TRACE_DIN_MISC,
	TRACE_DIN_COPYBACK,
	TRACE_DIN_INVALIDATE,
	TRACE_DIN_LABEL_COUNT
};

enum trace_din_format {
	TRACE_DIN_FORMAT_D,       /* extended din (Dinero IV's default) */
	TRACE_DIN_FORMAT_d,       /* traditional din */
	TRACE_DIN_FORMAT_BINARY,  /* tmusim's compact form */
	TRACE_DIN_FORMAT_COUNT
};

#define TRACE_DIN_MAGIC "TMUSDIN1"
/* The largest size a record may have: 64 KiB (Dinero's binary format has
 * 16 bits); larger is refused as absurd. */
#define TRACE_DIN_MAX_SIZE 0x10000u

struct trace_din_rec {
	enum trace_din_label label;
	uint64_t addr;
	uint64_t size;            /* bytes, 1..TRACE_DIN_MAX_SIZE (0 allowed for c and v: the whole cache) */
};

struct trace_din_reader {
	FILE *f;
	char path[1024];
	enum trace_din_format format;
	uint64_t line;            /* text: lines read */
	uint64_t offset;          /* bytes consumed */
	uint64_t records;
	uint64_t prev_addr, prev_size;   /* binary */
	size_t pos, len;
	bool eof;
	unsigned char buf[65536];
};

const char *trace_din_label_name(enum trace_din_label l);
const char *trace_din_format_name(enum trace_din_format f);

/*
 * Opens path ("-" is stdin) for reading as `text_format` (D or d), or as
 * the binary form when it starts with TRACE_DIN_MAGIC. Refuses a missing
 * file, a folder and an empty file. Returns 0, or -1 with a one-line reason
 * naming the file (nothing left open).
 */
int trace_din_open(struct trace_din_reader *r, const char *path, enum trace_din_format text_format,
		   char *err, size_t errlen);
/* The next record: 1, 0 at the end, or -1 with "FILE:LINE: problem (got X,
 * expected Y)" (binary: "FILE: byte N: ..."). */
int trace_din_next(struct trace_din_reader *r, struct trace_din_rec *rec, char *err, size_t errlen);
void trace_din_close(struct trace_din_reader *r);

/* The binary writer's state: the previous record. */
struct trace_din_writer {
	FILE *f;
	uint64_t prev_addr, prev_size;
	uint64_t records, bytes;
};
/* Writes the magic. */
void trace_din_write_begin(struct trace_din_writer *w, FILE *f);
/* Writes one record (read, ifetch, misc or copy-back; -1 for another label). */
int trace_din_write(struct trace_din_writer *w, const struct trace_din_rec *rec);

#endif
