/* tmusim_alloc.c — the allocator hook (tmusim_alloc.h). */
#include "tmusim_alloc.h"

#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* NULL: libc. Written by tmusim_set_allocator only (the embedder or a test),
 * read with acquire so a reader sees the struct the pointer was set to. */
static _Atomic(const struct tmusim_allocator *) installed;

void tmusim_set_allocator(const struct tmusim_allocator *a)
{
	atomic_store_explicit(&installed, a, memory_order_release);
}

const struct tmusim_allocator *tmusim_get_allocator(void)
{
	return atomic_load_explicit(&installed, memory_order_acquire);
}

void *tmusim_malloc(size_t size)
{
	const struct tmusim_allocator *a = tmusim_get_allocator();
	if (size == 0)
		size = 1;
	return a ? a->fn(a->ud, NULL, size) : malloc(size);
}

void *tmusim_calloc(size_t count, size_t size)
{
	if (count == 0 || size == 0)
		count = size = 1;
	if (count > SIZE_MAX / size)
		return NULL;
	const struct tmusim_allocator *a = tmusim_get_allocator();
	if (!a)
		return calloc(count, size);
	void *p = a->fn(a->ud, NULL, count * size);
	if (p)
		memset(p, 0, count * size);
	return p;
}

void *tmusim_realloc(void *ptr, size_t size)
{
	if (!ptr)
		return tmusim_malloc(size);
	if (size == 0) {
		tmusim_free(ptr);
		return NULL;
	}
	const struct tmusim_allocator *a = tmusim_get_allocator();
	return a ? a->fn(a->ud, ptr, size) : realloc(ptr, size);
}

void tmusim_free(void *ptr)
{
	if (!ptr)
		return;
	const struct tmusim_allocator *a = tmusim_get_allocator();
	if (a)
		a->fn(a->ud, ptr, 0);
	else
		free(ptr);
}
