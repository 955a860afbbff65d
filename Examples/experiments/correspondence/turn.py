# Turn a 2D or 3D float NRRD (gzip or raw, axis-aligned, isotropic) by +90 degrees about the z
# axis (2D: the origin) and shift it by t: p' = R p + t, R = [[0,-1],[1,0]] (3D: z kept). Writes
# the image and the 4x4 map turned frame -> input frame (p = R^T (p' - t)).
import sys, gzip, array, re
src, dst, tfile = sys.argv[1:4]
t = [float(v) for v in sys.argv[4:]]
raw = open(src, 'rb').read()
head, data = raw.split(b'\n\n', 1)
lines = head.decode().split('\n')
def field(name):
    for l in lines:
        if l.startswith(name + ':'): return l.split(':', 1)[1].strip()
sizes = list(map(int, field('sizes').split())); D = len(sizes)
assert len(t) == D
h = [float(v) for v in re.findall(r'[-0-9.eE+]+', field('space directions'))]
hs = h[0]
assert all(abs(h[a * D + b] - (hs if a == b else 0)) == 0 for a in range(D) for b in range(D)), 'axis-aligned isotropic only'
o = [float(v) for v in re.findall(r'[-0-9.eE+]+', field('space origin'))]
buf = gzip.decompress(data) if field('encoding') == 'gzip' else data
a = array.array('f'); a.frombytes(buf)
nx, ny = sizes[0], sizes[1]; nz = sizes[2] if D == 3 else 1
assert len(a) == nx * ny * nz
b = array.array('f', [0.0]) * len(a)
# new index (i', j', k) = (ny-1-j, i, k); the new fastest axis has size ny
for k in range(nz):
    for j in range(ny):
        row = (k * ny + j) * nx; ip = ny - 1 - j
        for i in range(nx):
            b[(k * nx + i) * ny + ip] = a[row + i]
no = [-o[1] + t[0] - hs * (ny - 1), o[0] + t[1]] + ([o[2] + t[2]] if D == 3 else [])
out = []
for l in lines:
    if l.startswith('sizes:'): l = 'sizes: ' + ' '.join(map(str, [ny, nx] + sizes[2:]))
    elif l.startswith('space origin:'): l = 'space origin: (' + ','.join('%.17g' % v for v in no) + ')'
    elif l.startswith('encoding:'): l = 'encoding: gzip'
    out.append(l)
open(dst, 'wb').write(('\n'.join(out) + '\n\n').encode() + gzip.compress(b.tobytes()))
tz = t[2] if D == 3 else 0.0
open(tfile, 'w').write('0 1 0 %.17g\n-1 0 0 %.17g\n0 0 1 %.17g\n0 0 0 1\n' % (-t[1], t[0], -tz))
