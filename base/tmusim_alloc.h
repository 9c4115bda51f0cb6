/*
 * tmusim_alloc.h — the library's one allocator, which an embedder (or a
 * test) may replace: every block the libraries (memsim/, tmu/, traces/,
 * sim/) allocate, grow or free goes through tmusim_malloc, tmusim_calloc,
 * tmusim_realloc and tmusim_free, and those call the installed allocator or,
 * when none is installed (the default), libc's malloc/calloc/realloc/free.
 * Only libc's own buffers (a FILE's, an open_memstream text) bypass it.
 *
 * This is the library's one piece of process-wide state (docs/decisions.md,
 * "The allocator hook"): blocks are handed between objects and to the caller
 * (sim_result arrays, a pipeline source's op buffer) and freed by functions
 * that take no allocator, so the allocator cannot live in the objects.
 */
#ifndef TMUSIM_ALLOC_H
#define TMUSIM_ALLOC_H

#include <stddef.h>

/*
 * A realloc-like function, as Lua's lua_Alloc without the old size:
 *   fn(ud, NULL, n)  allocates n > 0 bytes (aligned for any type), or NULL;
 *   fn(ud, p, n)     resizes block p to n > 0 bytes keeping its contents;
 *                    on failure returns NULL and p stays valid and unchanged;
 *   fn(ud, p, 0)     frees block p (never NULL) and returns NULL.
 * It is never called with (NULL, 0). It may be called from any thread that
 * runs library code (a sweep runs several), so it must be thread-safe.
 */
typedef void *(*tmusim_alloc_fn)(void *ud, void *ptr, size_t size);

struct tmusim_allocator {
	tmusim_alloc_fn fn;
	void *ud;
};

/*
 * Installs a (the caller keeps *a alive and unchanged while it is installed);
 * NULL restores libc's. Set it only while no library object, texture, result
 * or trace reader/writer is alive (a block must be freed by the allocator that
 * made it) and no other thread is in the library. Reading it is thread-safe
 * (an atomic load).
 */
void tmusim_set_allocator(const struct tmusim_allocator *a);
/* The installed allocator, NULL for libc's. */
const struct tmusim_allocator *tmusim_get_allocator(void);

/* The library's allocation calls (also for an embedder's code that grows a
 * block the library frees, such as tmu_pipe_pixel.buf). tmusim_malloc(0) and
 * tmusim_calloc with a zero count allocate one byte (a unique non-NULL
 * block); tmusim_calloc refuses an overflowing product (NULL);
 * tmusim_realloc(NULL, n) allocates, tmusim_realloc(p, 0) frees p and returns
 * NULL; tmusim_free(NULL) does nothing. */
void *tmusim_malloc(size_t size);
void *tmusim_calloc(size_t count, size_t size);
void *tmusim_realloc(void *ptr, size_t size);
void tmusim_free(void *ptr);

#endif
