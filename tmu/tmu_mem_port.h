/*
 * tmu_mem_port.h — the timed pipeline's memory side as a port: what the
 * texture unit's miss handler sends its L1 fill requests to and takes the
 * answers from, in the DRAMsim3 manner (can-accept, send, tick, pop). The
 * built-in timed L2 and DRAM (memsim/mem_timed) implement it
 * (tmu_mem_port_timed); a host simulator can pass its own.
 *
 * Contract, per simulated cycle `now` (non-decreasing from call to call):
 *   tick(now)        once, first: the port advances to now. 0, or -1 when it
 *                    failed (the pipeline stops with an error).
 *   pop(now, &resp)  then until false: answers with resp.cycle <= now (the
 *                    cycle the data is back at the L1), each send answered
 *                    exactly once, with its tag.
 *   can_accept(addr, now), send(req, now)   during the cycle, from the miss
 *                    handler: a send only right after a can_accept(addr)
 *                    that returned true, at the same cycle. send returns 0,
 *                    or -1 (failed: the pipeline stops with an error).
 *   next_event(now)  optional (NULL: every cycle is simulated): the earliest
 *                    cycle > now at which a pop may return something or a
 *                    refused can_accept may turn true; UINT64_MAX when nothing
 *                    is pending. The pipeline skips the cycles in between
 *                    (no tick, no pop) when its own stages are idle too, so
 *                    an event the port does not name is only seen at the next
 *                    cycle something else happens.
 * A request is one run of L1 sectors (or, with decode on fill, one
 * compressed block) within one L1 line. The pipeline counts its sends and
 * answers and is done only when every send was answered.
 */
#ifndef TMU_MEM_PORT_H
#define TMU_MEM_PORT_H

#include <stdbool.h>
#include <stdint.h>

struct mem_timed;

struct tmu_mem_req {
	uint64_t addr;            /* byte address, the first byte wanted */
	uint32_t size;            /* bytes, within one L1 line */
	uint64_t tag;             /* the pipeline's: handed back in the response */
};

struct tmu_mem_resp {
	uint64_t tag;             /* the request's */
	uint64_t cycle;           /* data back at the L1, <= the cycle it is popped */
};

struct tmu_mem_port {
	void *ctx;                /* the port's own state, passed to every call */
	bool (*can_accept)(void *ctx, uint64_t addr, uint64_t now);
	int (*send)(void *ctx, const struct tmu_mem_req *req, uint64_t now);
	int (*tick)(void *ctx, uint64_t now);
	bool (*pop)(void *ctx, uint64_t now, struct tmu_mem_resp *out);
	uint64_t (*next_event)(void *ctx, uint64_t now);   /* may be NULL */
};

/* The built-in timed L2 and DRAM as a port (the port borrows mt). */
struct tmu_mem_port tmu_mem_port_timed(struct mem_timed *mt);

/* Whether the port has every call but the optional next_event. */
bool tmu_mem_port_valid(const struct tmu_mem_port *port);

#endif
