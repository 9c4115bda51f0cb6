#!/usr/bin/env python3
# docs/experiments/softpipe_tile_cache.py TRACE.trace SAMPLER — docs/capture.md,
# "Validation": for each bilinear record of SAMPLER in a capture's text trace
# (tmusim trace convert X.tmt X.trace), the colour softpipe's 16-slot texture
# tile cache gives when a quad's tiles collide, against the true bilinear
# value and the captured colour. Counts the records off by more than half an
# 8-bit step and how many of them the cache emulation explains. Red only;
# 2D RGBA8 textures, mip none, repeat wrap (jellyfish's sampler 1).
import struct, math, sys, os
def f32(x): return struct.unpack('<f',struct.pack('<f',x))[0]
texs={}
trace, want = sys.argv[1], sys.argv[2]
lines=open(trace).read().split('\n')
src={}
for l in lines:
    if l.startswith('texture '):
        p=l.split(); tid=int(p[1]); s=l.split('source=')[1]; src[tid]=os.path.join(os.path.dirname(trace), s)
    if l=='records': break
def load(path):
    d=open(path,'rb').read(); w=struct.unpack_from('<I',d,16)[0]; h=struct.unpack_from('<I',d,12)[0]
    return (w,h,d[148:148+w*h*4])
start=lines.index('records')+1
n=0; off=0; bug_explains=0; other=0; seam=0
for l in lines[start:]:
    if not l: continue
    p=l.split()
    if p[4]!=want: continue
    tid=int(p[3])
    if tid not in texs: texs[tid]=load(src[tid])
    w,h,data=texs[tid]
    s=f32(float(p[6])); t=f32(float(p[7])); cap=[float(x) for x in p[12:16]]
    u=f32(f32(s*w)-0.5); v=f32(f32(t*h)-0.5)
    i0=math.floor(u); j0=math.floor(v); a=f32(u-i0); b=f32(v-j0)
    x0=i0%w; y0=j0%h; x1=(x0+1)%w; y1=(y0+1)%h
    coords=[(x0,y0),(x1,y0),(x0,y1),(x1,y1)]
    # softpipe tile cache emulation: 16 slots, tile 32
    slots={}; ptrs=[]
    for (x,y) in coords:
        tx,ty=x//32,y//32; slot=(tx+9*ty)%16
        slots[slot]=(tx,ty); ptrs.append((slot,x%32,y%32))
    # after all fetches, each pointer reads the tile now in its slot
    tex=[]
    for (slot,lx,ly) in ptrs:
        tx,ty=slots[slot]; gx=tx*32+lx; gy=ty*32+ly
        tex.append(data[4*(gy*w+gx)])
    true=[data[4*(y*w+x)] for (x,y) in coords]
    lerp=lambda x,v0,v1: v0+x*(v1-v0)
    bug=lerp(b, lerp(a,tex[0],tex[1]), lerp(a,tex[2],tex[3]))/255
    tru=lerp(b, lerp(a,true[0],true[1]), lerp(a,true[2],true[3]))/255
    n+=1
    if abs(tru-cap[0])>0.5/255:
        off+=1
        if abs(bug-cap[0])<1e-5: bug_explains+=1
        else: other+=1
print('sampler', want, 'records',n,'off',off,'explained by tile-cache emulation',bug_explains,'other',other)
