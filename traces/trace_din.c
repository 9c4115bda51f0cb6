/* trace_din.c — din traces read as a stream, and their binary form (see trace_din.h). */
#include "trace_din.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>

static const char *const label_names[TRACE_DIN_LABEL_COUNT] = {
	"read", "write", "ifetch", "misc", "copy-back", "invalidate"
};
static const char label_letters[TRACE_DIN_LABEL_COUNT + 1] = "rwimcv";
static const char *const format_names[TRACE_DIN_FORMAT_COUNT] = { "D", "d", "binary" };

const char *trace_din_label_name(enum trace_din_label l)
{
	return (unsigned)l < TRACE_DIN_LABEL_COUNT ? label_names[l] : "?";
}

const char *trace_din_format_name(enum trace_din_format f)
{
	return (unsigned)f < TRACE_DIN_FORMAT_COUNT ? format_names[f] : "?";
}

/* Refills the buffer after keeping its unread bytes. Returns the bytes
 * added, 0 at the end, -1 on a read error. */
static long refill(struct trace_din_reader *r)
{
	if (r->eof)
		return 0;
	if (r->pos > 0) {
		memmove(r->buf, r->buf + r->pos, r->len - r->pos);
		r->len -= r->pos;
		r->pos = 0;
	}
	size_t got = fread(r->buf + r->len, 1, sizeof(r->buf) - r->len, r->f);
	r->len += got;
	if (got == 0) {
		r->eof = true;
		return ferror(r->f) ? -1 : 0;
	}
	return (long)got;
}

int trace_din_open(struct trace_din_reader *r, const char *path, enum trace_din_format text_format,
		   char *err, size_t errlen)
{
	memset(r, 0, sizeof(*r) - sizeof(r->buf));
	snprintf(r->path, sizeof(r->path), "%s", path);
	r->format = text_format == TRACE_DIN_FORMAT_d ? TRACE_DIN_FORMAT_d : TRACE_DIN_FORMAT_D;
	struct stat st;
	if (strcmp(path, "-") == 0) {
		r->f = stdin;
	} else {
		if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
			snprintf(err, errlen, "%s: is a folder (expected a din trace file)", path);
			return -1;
		}
		r->f = fopen(path, "rb");
		if (!r->f) {
			snprintf(err, errlen, "%s: cannot open (%s)", path, strerror(errno));
			return -1;
		}
	}
	if (refill(r) < 0) {
		snprintf(err, errlen, "%s: read error (%s)", path, strerror(errno));
		trace_din_close(r);
		return -1;
	}
	/* a short file may need a second read to show the magic (a pipe) */
	while (r->len < 8 && !r->eof)
		if (refill(r) < 0)
			break;
	if (r->len == 0) {
		snprintf(err, errlen, "%s: empty trace (expected din records)", path);
		trace_din_close(r);
		return -1;
	}
	if (r->len >= 8 && memcmp(r->buf, TRACE_DIN_MAGIC, 8) == 0) {
		r->format = TRACE_DIN_FORMAT_BINARY;
		r->pos = 8;
		r->offset = 8;
	}
	return 0;
}

void trace_din_close(struct trace_din_reader *r)
{
	if (r->f && r->f != stdin)
		fclose(r->f);
	r->f = NULL;
}

/* A hexadecimal field of s[0..n) with an optional 0x: 0, or -1 with what
 * is wrong (empty, not hex, more than 64 bits). */
static int parse_hex(const char *s, size_t n, uint64_t *v, const char **why)
{
	if (n >= 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
		s += 2;
		n -= 2;
	}
	if (n == 0) {
		*why = "no digits";
		return -1;
	}
	while (n > 1 && *s == '0') {
		s++;
		n--;
	}
	if (n > 16) {
		*why = "does not fit 64 bits";
		return -1;
	}
	uint64_t x = 0;
	for (size_t i = 0; i < n; i++) {
		unsigned c = (unsigned char)s[i], d;
		if (c >= '0' && c <= '9')
			d = c - '0';
		else if ((c | 0x20) >= 'a' && (c | 0x20) <= 'f')
			d = (c | 0x20) - 'a' + 10;
		else {
			*why = "not a hexadecimal number";
			return -1;
		}
		x = x << 4 | d;
	}
	*v = x;
	return 0;
}

/* The next field of [*p, end): its start and length (0 at the end). */
static size_t field(const char **p, const char *end, const char **start)
{
	const char *s = *p;
	while (s < end && (*s == ' ' || *s == '\t'))
		s++;
	*start = s;
	while (s < end && *s != ' ' && *s != '\t')
		s++;
	*p = s;
	return (size_t)(s - *start);
}

static int bad_line(struct trace_din_reader *r, char *err, size_t errlen, const char *what,
		    const char *got, size_t gotlen, const char *expected)
{
	snprintf(err, errlen, "%s:%llu: %s (got \"%.*s\", expected %s)", r->path,
		 (unsigned long long)r->line, what, (int)(gotlen > 40 ? 40 : gotlen), got, expected);
	return -1;
}

static int next_text(struct trace_din_reader *r, struct trace_din_rec *rec, char *err, size_t errlen)
{
	unsigned char *nl;
	for (;;) {
		nl = memchr(r->buf + r->pos, '\n', r->len - r->pos);
		if (nl || r->eof)
			break;
		if (r->pos == 0 && r->len == sizeof(r->buf)) {
			snprintf(err, errlen, "%s:%llu: line longer than %zu bytes (binary data?)", r->path,
				 (unsigned long long)r->line + 1, sizeof(r->buf));
			return -1;
		}
		if (refill(r) < 0) {
			snprintf(err, errlen, "%s:%llu: read error (%s)", r->path,
				 (unsigned long long)r->line + 1, strerror(errno));
			return -1;
		}
	}
	if (r->pos == r->len)
		return 0;
	const char *s = (const char *)r->buf + r->pos;
	const char *end = nl ? (const char *)nl : (const char *)r->buf + r->len;
	r->offset += (uint64_t)(end - s) + (nl ? 1 : 0);
	r->pos = (size_t)(end - (const char *)r->buf) + (nl ? 1 : 0);
	r->line++;
	if (end > s && end[-1] == '\r')
		end--;
	for (const char *q = s; q < end; q++) {
		unsigned char c = (unsigned char)*q;
		if ((c < 0x20 && c != '\t') || c >= 0x7f) {
			snprintf(err, errlen, "%s:%llu: binary data (byte 0x%02x at column %zu; expected a text din record or a %s file)",
				 r->path, (unsigned long long)r->line, c, (size_t)(q - s) + 1, TRACE_DIN_MAGIC);
			return -1;
		}
	}
	const char *p = s, *f1, *f2, *f3;
	size_t n1 = field(&p, end, &f1);
	size_t n2 = field(&p, end, &f2);
	size_t n3 = field(&p, end, &f3);
	bool trad = r->format == TRACE_DIN_FORMAT_d;
	const char *form = trad ? "LABEL ADDRESS, LABEL 0..5" : "LABEL ADDRESS SIZE, LABEL one of rwimcv";
	if (n1 == 0)
		return bad_line(r, err, errlen, "empty line", s, (size_t)(end - s), form);
	if (n1 != 1 || (trad ? (*f1 < '0' || *f1 > '5') : !strchr(label_letters, *f1) || !*f1))
		return bad_line(r, err, errlen, "unknown label", f1, n1, trad ? "0..5" : "one of r w i m c v");
	rec->label = trad ? (enum trace_din_label)(*f1 - '0') :
			    (enum trace_din_label)(strchr(label_letters, *f1) - label_letters);
	const char *why;
	if (n2 == 0)
		return bad_line(r, err, errlen, "missing address", s, (size_t)(end - s), form);
	if (parse_hex(f2, n2, &rec->addr, &why) < 0)
		return bad_line(r, err, errlen, why[0] == 'd' ? "address does not fit 64 bits" :
				"bad address", f2, n2, "a hexadecimal address");
	if (trad) {
		/* Dinero IV's reading of Dinero III traces */
		rec->addr &= ~(uint64_t)3;
		rec->size = 4;
	} else {
		if (n3 == 0)
			return bad_line(r, err, errlen, "missing size", s, (size_t)(end - s), form);
		if (parse_hex(f3, n3, &rec->size, &why) < 0)
			return bad_line(r, err, errlen, "bad size", f3, n3, "a hexadecimal size");
	}
	bool whole = rec->label == TRACE_DIN_COPYBACK || rec->label == TRACE_DIN_INVALIDATE;
	if ((rec->size == 0 && !whole) || rec->size > TRACE_DIN_MAX_SIZE)
		return bad_line(r, err, errlen, "absurd size", f3, n3, whole ? "0..10000 (hex)" : "1..10000 (hex)");
	if (rec->size && rec->addr + (rec->size - 1) < rec->addr)
		return bad_line(r, err, errlen, "record runs past the top of the address space", f2, n2,
				"address + size <= 2^64");
	r->records++;
	return 1;
}

static int get_byte(struct trace_din_reader *r)
{
	if (r->pos == r->len && refill(r) <= 0)
		return -1;
	r->offset++;
	return r->buf[r->pos++];
}

static int bad_bin(struct trace_din_reader *r, uint64_t at, char *err, size_t errlen, const char *what)
{
	snprintf(err, errlen, "%s: byte %llu: %s (record %llu of a %s stream)", r->path,
		 (unsigned long long)at, what, (unsigned long long)r->records + 1, TRACE_DIN_MAGIC);
	return -1;
}

static int next_binary(struct trace_din_reader *r, struct trace_din_rec *rec, char *err, size_t errlen)
{
	uint64_t at = r->offset;
	int b = get_byte(r);
	if (b < 0) {
		if (ferror(r->f))
			return bad_bin(r, at, err, errlen, "read error");
		return 0;
	}
	static const enum trace_din_label codes[4] = { TRACE_DIN_READ, TRACE_DIN_IFETCH,
						       TRACE_DIN_MISC, TRACE_DIN_COPYBACK };
	rec->label = codes[b & 3];
	bool same = b & 4;
	uint64_t v = (uint64_t)(b >> 3 & 15);
	unsigned shift = 4;
	while (b & 0x80) {
		if ((b = get_byte(r)) < 0)
			return bad_bin(r, at, err, errlen, "truncated record");
		if (shift >= 64 || (shift > 57 && (uint64_t)(b & 0x7f) >> (64 - shift)))
			return bad_bin(r, at, err, errlen, "address delta longer than 64 bits");
		v |= (uint64_t)(b & 0x7f) << shift;
		shift += 7;
	}
	uint64_t d = (v >> 1) ^ (0 - (v & 1));
	rec->addr = r->prev_addr + d;
	if (same) {
		rec->size = r->prev_size;
	} else {
		uint64_t s = 0;
		shift = 0;
		do {
			if ((b = get_byte(r)) < 0)
				return bad_bin(r, at, err, errlen, "truncated record");
			if (shift > 56)
				return bad_bin(r, at, err, errlen, "size longer than 64 bits");
			s |= (uint64_t)(b & 0x7f) << shift;
			shift += 7;
		} while (b & 0x80);
		rec->size = s;
	}
	if ((rec->size == 0 && rec->label != TRACE_DIN_COPYBACK) || rec->size > TRACE_DIN_MAX_SIZE) {
		char m[96];
		snprintf(m, sizeof(m), "absurd size (got 0x%llx, expected 1..0x%x)",
			 (unsigned long long)rec->size, TRACE_DIN_MAX_SIZE);
		return bad_bin(r, at, err, errlen, m);
	}
	if (rec->size && rec->addr + (rec->size - 1) < rec->addr)
		return bad_bin(r, at, err, errlen, "record runs past the top of the address space");
	r->prev_addr = rec->addr;
	r->prev_size = rec->size;
	r->records++;
	return 1;
}

int trace_din_next(struct trace_din_reader *r, struct trace_din_rec *rec, char *err, size_t errlen)
{
	if (r->format == TRACE_DIN_FORMAT_BINARY)
		return next_binary(r, rec, err, errlen);
	return next_text(r, rec, err, errlen);
}

void trace_din_write_begin(struct trace_din_writer *w, FILE *f)
{
	memset(w, 0, sizeof(*w));
	w->f = f;
	fwrite(TRACE_DIN_MAGIC, 1, 8, f);
	w->bytes = 8;
}

int trace_din_write(struct trace_din_writer *w, const struct trace_din_rec *rec)
{
	int code;
	switch (rec->label) {
	case TRACE_DIN_READ: code = 0; break;
	case TRACE_DIN_IFETCH: code = 1; break;
	case TRACE_DIN_MISC: code = 2; break;
	case TRACE_DIN_COPYBACK: code = 3; break;
	default: return -1;
	}
	unsigned char b[24];
	size_t n = 0;
	uint64_t d = rec->addr - w->prev_addr;
	uint64_t v = (d << 1) ^ (0 - (d >> 63));
	bool same = w->records > 0 && rec->size == w->prev_size;
	b[n] = (unsigned char)(code | (same ? 4 : 0) | (v & 15) << 3);
	v >>= 4;
	while (v) {
		b[n++] |= 0x80;
		b[n] = (unsigned char)(v & 0x7f);
		v >>= 7;
	}
	n++;
	if (!same) {
		uint64_t s = rec->size;
		do {
			b[n] = (unsigned char)(s & 0x7f);
			s >>= 7;
			b[n++] |= s ? 0x80 : 0;
		} while (s);
	}
	fwrite(b, 1, n, w->f);
	w->prev_addr = rec->addr;
	w->prev_size = rec->size;
	w->records++;
	w->bytes += n;
	return 0;
}
