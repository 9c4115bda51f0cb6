/*
 * tmu_dds.c — DDS texture files: the legacy header (FourCC DXT1 / DXT5, or
 * ATI1 / BC4U / ATI2 / BC5U, or 32-bit RGBA masks) and the DX10 header
 * (DXGI RGBA8, BC1, BC3, BC7, UNORM or sRGB; BC4, BC5 UNORM), with their
 * mip chains. Every header field and size is checked;
 * the data must be exactly the levels the header announces.
 * Leaves out: cube maps, volumes, arrays, other formats (clear errors), the
 * SNORM BC4/BC5 (ATI1 SNORM, BC4S, BC5S; DXGI 81, 84) and the typeless ones.
 * Reference: the DDS file layout of the Direct3D documentation
 * (DDS_HEADER, DDS_PIXELFORMAT, DDS_HEADER_DXT10).
 */
#include "tmu_dds.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "tmusim_alloc.h"

#define DDSD_MIPMAPCOUNT 0x20000u
#define DDPF_ALPHAPIXELS 0x1u
#define DDPF_FOURCC 0x4u
#define DDPF_RGB 0x40u
#define DDSCAPS2_CUBEMAP 0x200u
#define DDSCAPS2_VOLUME 0x200000u

static uint32_t rd32(const uint8_t *p)
{
	return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static uint32_t fourcc(const char *s)
{
	return (uint32_t)(uint8_t)s[0] | (uint32_t)(uint8_t)s[1] << 8 | (uint32_t)(uint8_t)s[2] << 16 |
	       (uint32_t)(uint8_t)s[3] << 24;
}

struct tmu_texture *tmu_dds_parse(const uint8_t *buf, size_t len, char *err, size_t errlen)
{
	if (len < 128 || memcmp(buf, "DDS ", 4) != 0) {
		snprintf(err, errlen, "not a DDS file (%s)", len < 128 ? "shorter than its 128-byte header" :
			 "bad magic, expected \"DDS \"");
		return NULL;
	}
	const uint8_t *h = buf + 4, *pf = h + 72;
	uint32_t size = rd32(h), flags = rd32(h + 4), height = rd32(h + 8), width = rd32(h + 12);
	uint32_t depth = rd32(h + 20), mips = rd32(h + 24);
	uint32_t pf_size = rd32(pf), pf_flags = rd32(pf + 4), cc = rd32(pf + 8);
	uint32_t bits = rd32(pf + 12), rmask = rd32(pf + 16), gmask = rd32(pf + 20),
		 bmask = rd32(pf + 24), amask = rd32(pf + 28);
	uint32_t caps2 = rd32(h + 108);
	if (size != 124) {
		snprintf(err, errlen, "DDS header size %u (expected 124)", size);
		return NULL;
	}
	if (pf_size != 32) {
		snprintf(err, errlen, "DDS pixel-format size %u (expected 32)", pf_size);
		return NULL;
	}
	if (width < 1 || height < 1 || width > TMU_MAX_DIM || height > TMU_MAX_DIM) {
		snprintf(err, errlen, "DDS size %ux%u (expected 1..%u per side)", width, height, TMU_MAX_DIM);
		return NULL;
	}
	if (caps2 & (DDSCAPS2_CUBEMAP | DDSCAPS2_VOLUME) || depth > 1) {
		snprintf(err, errlen, "DDS cube maps and volumes are not supported");
		return NULL;
	}
	unsigned full = tmu_full_levels(width, height);
	unsigned levels = flags & DDSD_MIPMAPCOUNT ? mips : 1;
	if (levels == 0)
		levels = 1;
	if (levels > full) {
		snprintf(err, errlen, "DDS mip count %u (a %ux%u texture has at most %u levels)", mips,
			 width, height, full);
		return NULL;
	}
	size_t off = 128;
	enum tmu_compression comp = TMU_COMPRESSION_NONE;
	bool srgb = true;
	if (pf_flags & DDPF_FOURCC) {
		if (cc == fourcc("DXT1")) {
			comp = TMU_COMPRESSION_BC1;
		} else if (cc == fourcc("DXT5")) {
			comp = TMU_COMPRESSION_BC3;
		} else if (cc == fourcc("ATI1") || cc == fourcc("BC4U")) {
			comp = TMU_COMPRESSION_BC4;    /* BC4 and BC5 are UNORM: linear */
			srgb = false;
		} else if (cc == fourcc("ATI2") || cc == fourcc("BC5U")) {
			comp = TMU_COMPRESSION_BC5;
			srgb = false;
		} else if (cc == fourcc("DX10")) {
			if (len < 148) {
				snprintf(err, errlen, "DDS DX10 header truncated (file of %zu bytes)", len);
				return NULL;
			}
			const uint8_t *x = buf + 128;
			uint32_t dxgi = rd32(x), dim = rd32(x + 4), misc = rd32(x + 8), array = rd32(x + 12);
			off = 148;
			if (dim != 3 || array != 1 || (misc & 4)) {
				snprintf(err, errlen, "DDS DX10: only single 2D textures (got dimension %u, array %u, misc 0x%x)",
					 dim, array, misc);
				return NULL;
			}
			switch (dxgi) {
			case 28: srgb = false; break;
			case 29: break;
			case 71: comp = TMU_COMPRESSION_BC1; srgb = false; break;
			case 72: comp = TMU_COMPRESSION_BC1; break;
			case 77: comp = TMU_COMPRESSION_BC3; srgb = false; break;
			case 78: comp = TMU_COMPRESSION_BC3; break;
			case 80: comp = TMU_COMPRESSION_BC4; srgb = false; break;
			case 83: comp = TMU_COMPRESSION_BC5; srgb = false; break;
			case 98: comp = TMU_COMPRESSION_BC7; srgb = false; break;
			case 99: comp = TMU_COMPRESSION_BC7; break;
			default:
				snprintf(err, errlen, "DDS DXGI format %u not supported (expected 28, 29 RGBA8; 71, 72 BC1; 77, 78 BC3; 80 BC4; 83 BC5; 98, 99 BC7)",
					 dxgi);
				return NULL;
			}
		} else {
			snprintf(err, errlen, "DDS FourCC 0x%08x not supported (expected DXT1, DXT5, ATI1, BC4U, ATI2, BC5U or DX10)", cc);
			return NULL;
		}
	} else if ((pf_flags & DDPF_RGB) && bits == 32 && rmask == 0xff && gmask == 0xff00 &&
		   bmask == 0xff0000 && (amask == 0xff000000u || !(pf_flags & DDPF_ALPHAPIXELS))) {
		/* RGBA8 (or RGBX8) */
	} else {
		snprintf(err, errlen, "DDS pixel format not supported (flags 0x%x, %u bits; expected RGBA8, DXT1, DXT5 or DX10)",
			 pf_flags, bits);
		return NULL;
	}
	/* the exact size of the levels */
	unsigned bb = tmu_bc_block_bytes(comp);
	uint64_t need = 0;
	for (unsigned k = 0; k < levels; k++) {
		uint64_t w = width >> k ? width >> k : 1, hh = height >> k ? height >> k : 1;
		need += bb ? ((w + 3) / 4) * ((hh + 3) / 4) * bb : w * hh * 4;
	}
	if (len - off != need) {
		snprintf(err, errlen, "DDS data is %zu bytes from byte offset %zu (the header announces %u levels of %llu bytes)",
			 len - off, off, levels, (unsigned long long)need);
		return NULL;
	}
	struct tmu_texture *t = tmu_texture_create(srgb ? TMU_FORMAT_RGBA8_SRGB : TMU_FORMAT_RGBA8_UNORM,
						   width, height, levels, err, errlen);
	if (!t)
		return NULL;
	const uint8_t *p = buf + off;
	uint8_t texels[64];
	for (unsigned k = 0; k < levels; k++) {
		struct tmu_level *l = &t->level[k];
		if (!bb) {
			memcpy(l->data, p, (size_t)l->width * l->height * 4);
			if (!(pf_flags & DDPF_ALPHAPIXELS) && !(pf_flags & DDPF_FOURCC))
				for (size_t i = 0; i < (size_t)l->width * l->height; i++)
					l->data[4 * i + 3] = 255;
			p += (size_t)l->width * l->height * 4;
			continue;
		}
		for (uint32_t by = 0; by < l->height; by += 4) {
			for (uint32_t bx = 0; bx < l->width; bx += 4, p += bb) {
				tmu_bc_decode(comp, p, texels);
				for (unsigned i = 0; i < 16; i++) {
					uint32_t x = bx + i % 4, y = by + i / 4;
					if (x < l->width && y < l->height)
						memcpy(l->data + 4 * ((size_t)y * l->width + x), texels + 4 * i, 4);
				}
			}
		}
	}
	t->compression = comp;
	return t;
}

struct tmu_texture *tmu_dds_load(const char *path, char *err, size_t errlen)
{
	char why[400];
	FILE *f = fopen(path, "rb");
	if (!f) {
		snprintf(err, errlen, "%s: cannot open (%s)", path, strerror(errno));
		return NULL;
	}
	uint8_t *buf = NULL;
	long n = -1;
	if (fseek(f, 0, SEEK_END) == 0)
		n = ftell(f);
	rewind(f);
	/* the largest legal file: 16384^2 RGBA8 with its chain, 1.4 GB */
	if (n < 0 || (unsigned long)n > (3ull << 29)) {
		fclose(f);
		snprintf(err, errlen, "%s: not a readable file of at most 1.5 GiB", path);
		return NULL;
	}
	buf = tmusim_malloc((size_t)n + 1);
	if (!buf || fread(buf, 1, (size_t)n, f) != (size_t)n) {
		fclose(f);
		tmusim_free(buf);
		snprintf(err, errlen, "%s: cannot read", path);
		return NULL;
	}
	fclose(f);
	struct tmu_texture *t = tmu_dds_parse(buf, (size_t)n, why, sizeof(why));
	tmusim_free(buf);
	if (!t)
		snprintf(err, errlen, "%s: %s", path, why);
	return t;
}
