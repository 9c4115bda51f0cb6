/*
 * tmu_dds.c — DDS texture files: the legacy header (FourCC DXT1 / DXT5, or
 * ATI1 / BC4U / ATI2 / BC5U, or 32-bit RGBA masks) and the DX10 header
 * (DXGI RGBA8, BC1, BC3, BC7, UNORM or sRGB; BC4, BC5 UNORM), with their
 * mip chains, of every texture type: 2D arrays (DX10 arraySize > 1), cube
 * maps (legacy DDSCAPS2_CUBEMAP with all six faces; DX10 miscFlag
 * TEXTURECUBE with arraySize 1) and volumes (legacy DDSCAPS2_VOLUME or
 * DDSD_DEPTH; DX10 resourceDimension 4). Every header field and size is
 * checked; the data must be exactly the levels the header announces, in
 * the DDS order: an array's slices (a cube's faces +X, -X, +Y, -Y, +Z, -Z)
 * one after another, each with its whole mip chain; a volume level by
 * level, each level's slices together (BC blocks per slice).
 * Leaves out: cube-map arrays, cube maps missing faces, 1D textures, other
 * formats (clear errors), the SNORM BC4/BC5 (ATI1 SNORM, BC4S, BC5S; DXGI
 * 81, 84) and the typeless ones.
 * Reference: the DDS file layout of the Direct3D documentation
 * (DDS_HEADER, DDS_PIXELFORMAT, DDS_HEADER_DXT10, "Using Texture Arrays",
 * "Cubic Environment Maps", "Volume Texture Resources").
 */
#include "tmu_dds.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "tmusim_alloc.h"

#define DDSD_MIPMAPCOUNT 0x20000u
#define DDSD_DEPTH 0x800000u
#define DDSCAPS2_ALLFACES 0xfc00u   /* POSITIVEX .. NEGATIVEZ */
#define DX10_DIM_TEXTURE2D 3u
#define DX10_DIM_TEXTURE3D 4u
#define DX10_MISC_TEXTURECUBE 0x4u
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

/* One slice z of a level from p (RGBA8 texels, or BC blocks decoded);
 * returns the byte after it. */
static const uint8_t *read_slice(const uint8_t *p, enum tmu_compression comp, unsigned bb,
				 bool opaque, struct tmu_level *l, uint32_t z)
{
	size_t n = (size_t)l->width * l->height;
	uint8_t *dst = l->data + 4 * n * z;
	if (!bb) {
		memcpy(dst, p, n * 4);
		if (opaque)
			for (size_t i = 0; i < n; i++)
				dst[4 * i + 3] = 255;
		return p + n * 4;
	}
	uint8_t texels[64];
	for (uint32_t by = 0; by < l->height; by += 4) {
		for (uint32_t bx = 0; bx < l->width; bx += 4, p += bb) {
			tmu_bc_decode(comp, p, texels);
			for (unsigned i = 0; i < 16; i++) {
				uint32_t x = bx + i % 4, y = by + i / 4;
				if (x < l->width && y < l->height)
					memcpy(dst + 4 * ((size_t)y * l->width + x), texels + 4 * i, 4);
			}
		}
	}
	return p;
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
	/* the type from the legacy caps (a DX10 header decides below) */
	enum tmu_tex_type type = TMU_TEX_2D;
	uint32_t slices = 1;
	if (caps2 & DDSCAPS2_CUBEMAP) {
		if ((caps2 & DDSCAPS2_ALLFACES) != DDSCAPS2_ALLFACES) {
			snprintf(err, errlen, "DDS cube maps need all six faces (got caps2 0x%x, expected the face bits 0x%x)",
				 caps2, DDSCAPS2_ALLFACES);
			return NULL;
		}
		type = TMU_TEX_CUBE;
		slices = 6;
	} else if ((caps2 & DDSCAPS2_VOLUME) || ((flags & DDSD_DEPTH) && depth > 1)) {
		type = TMU_TEX_3D;
		slices = depth ? depth : 1;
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
			if (array < 1) {
				snprintf(err, errlen, "DDS DX10 arraySize 0 (expected at least 1)");
				return NULL;
			}
			if (dim == DX10_DIM_TEXTURE3D && array == 1 && !(misc & DX10_MISC_TEXTURECUBE)) {
				type = TMU_TEX_3D;
				slices = depth ? depth : 1;
			} else if (dim == DX10_DIM_TEXTURE2D && (misc & DX10_MISC_TEXTURECUBE)) {
				if (array != 1) {
					snprintf(err, errlen, "DDS DX10 cube-map arrays are not supported (got arraySize %u cubes, expected 1)",
						 array);
					return NULL;
				}
				type = TMU_TEX_CUBE;
				slices = 6;
			} else if (dim == DX10_DIM_TEXTURE2D) {
				type = array > 1 ? TMU_TEX_2D_ARRAY : TMU_TEX_2D;
				slices = array;
			} else {
				snprintf(err, errlen, "DDS DX10: resource dimension %u, arraySize %u, misc 0x%x not supported (expected 3 = 2D or 2D array, 3 with misc 0x4 = one cube, 4 = 3D with arraySize 1)",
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
	if (type == TMU_TEX_3D && (slices > TMU_MAX_DEPTH)) {
		snprintf(err, errlen, "DDS volume depth %u (expected 1..%u)", slices, TMU_MAX_DEPTH);
		return NULL;
	}
	if (type == TMU_TEX_2D_ARRAY && slices > TMU_MAX_LAYERS) {
		snprintf(err, errlen, "DDS arraySize %u (expected 1..%u)", slices, TMU_MAX_LAYERS);
		return NULL;
	}
	if (type == TMU_TEX_CUBE && width != height) {
		snprintf(err, errlen, "DDS cube map of %ux%u faces (expected square faces)", width, height);
		return NULL;
	}
	unsigned full = tmu_full_levels(width, height);
	if (type == TMU_TEX_3D && tmu_full_levels(slices, 1) > full)
		full = tmu_full_levels(slices, 1);
	unsigned levels = flags & DDSD_MIPMAPCOUNT ? mips : 1;
	if (levels == 0)
		levels = 1;
	if (levels > full) {
		snprintf(err, errlen, "DDS mip count %u (a %ux%u%s texture has at most %u levels)", mips,
			 width, height, type == TMU_TEX_3D ? "xD" : "", full);
		return NULL;
	}
	/* the exact size of the levels: per slice for arrays and cubes (each
	 * slice's whole chain), per level's slices for a volume */
	unsigned bb = tmu_bc_block_bytes(comp);
	uint64_t need = 0;
	for (unsigned k = 0; k < levels; k++) {
		uint64_t w = width >> k ? width >> k : 1, hh = height >> k ? height >> k : 1;
		uint64_t d = type == TMU_TEX_3D ? (slices >> k ? slices >> k : 1) : slices;
		need += d * (bb ? ((w + 3) / 4) * ((hh + 3) / 4) * bb : w * hh * 4);
	}
	if (len - off != need) {
		snprintf(err, errlen, "DDS data is %zu bytes from byte offset %zu (the header announces %s%u slices of %u levels, %llu bytes)",
			 len - off, off, tmu_tex_type_names[type], slices, levels,
			 (unsigned long long)need);
		return NULL;
	}
	struct tmu_texture *t = tmu_texture_create_typed(srgb ? TMU_FORMAT_RGBA8_SRGB : TMU_FORMAT_RGBA8_UNORM,
							 type, width, height, slices, levels, err, errlen);
	if (!t)
		return NULL;
	const uint8_t *p = buf + off;
	bool opaque = !(pf_flags & DDPF_ALPHAPIXELS) && !(pf_flags & DDPF_FOURCC);
	if (type == TMU_TEX_3D) {
		for (unsigned k = 0; k < levels; k++)
			for (uint32_t z = 0; z < t->level[k].depth; z++)
				p = read_slice(p, comp, bb, opaque, &t->level[k], z);
	} else {
		for (uint32_t z = 0; z < slices; z++)
			for (unsigned k = 0; k < levels; k++)
				p = read_slice(p, comp, bb, opaque, &t->level[k], z);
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
