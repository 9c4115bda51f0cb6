/*
 * cli_deflate.h — a streaming DEFLATE compressor (RFC 1951) for the PNG
 * writer: LZ77 over a 32 KB window with hash chains and one-step lazy
 * matching, blocks of dynamic Huffman codes (RFC 1951 3.2.7), their code
 * lengths limited to 15 (7 for the code-length code). Bounded memory
 * whatever the input: a 64 KB window, the hash tables, one block's symbols.
 * The output goes to a callback as it is made; the zlib wrapper (header,
 * Adler-32) is the caller's.
 */
#ifndef CLI_DEFLATE_H
#define CLI_DEFLATE_H

#include <stddef.h>
#include <stdint.h>

/* Receives compressed bytes; returns 0, or -1 to stop (the error is the caller's). */
typedef int (*cli_deflate_out_fn)(void *ctx, const uint8_t *p, size_t n);

struct cli_deflate;

/* NULL when out of memory. */
struct cli_deflate *cli_deflate_create(cli_deflate_out_fn out, void *ctx);
/* Appends input; 0, or -1 when out failed. */
int cli_deflate_write(struct cli_deflate *d, const uint8_t *p, size_t n);
/* Compresses what is left and ends the stream (a final block); 0 or -1. */
int cli_deflate_finish(struct cli_deflate *d);
void cli_deflate_destroy(struct cli_deflate *d);

#endif
