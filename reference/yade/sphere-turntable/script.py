# YADE 2023.02a script written by gbpm for case sphere-turntable; run: yade -n -j1 -x script.py
import math, time
from yade import *
from yade import utils

DT = 9.99999999999999955e-8
STEPS = 4000
DUMP = 100
FRAME = 100
G = Vector3(0.00000000000000000e0, 0.00000000000000000e0, -9.81000000000000050e0)
MATS = []
# material 0: grain
# Per-material values: contacts combine them in series (twice the contact values for one material).
MATS.append(O.materials.append(ViscElMat(kn=4.00000000000000000e3, ks=1.00000000000000000e3, cn=8.79999999999999949e-2, cs=0.00000000000000000e0, frictionAngle=math.atan(5.00000000000000000e-1), density=2.50000000000000000e3)))
IP2 = Ip2_ViscElMat_ViscElMat_ViscElPhys()
LAW2 = Law2_ScGeom_ViscElPhys_Basic()
O.bodies.append(utils.facet([Vector3(-4.99999988824129105e-3, -4.99999988824129105e-3, 0.00000000000000000e0), Vector3(4.99999988824129105e-3, -4.99999988824129105e-3, 0.00000000000000000e0), Vector3(4.99999988824129105e-3, 4.99999988824129105e-3, 0.00000000000000000e0)], fixed=True, material=MATS[0]))
O.bodies.append(utils.facet([Vector3(-4.99999988824129105e-3, -4.99999988824129105e-3, 0.00000000000000000e0), Vector3(4.99999988824129105e-3, 4.99999988824129105e-3, 0.00000000000000000e0), Vector3(-4.99999988824129105e-3, 4.99999988824129105e-3, 0.00000000000000000e0)], fixed=True, material=MATS[0]))
NW = 2
TURNING = (list(range(0, 2)), Vector3(0.00000000000000000e0, 0.00000000000000000e0, 0.00000000000000000e0))
def torque():
    t = Vector3(0, 0, 0)
    for i in TURNING[0]:
        t += O.forces.t(i) + (O.bodies[i].state.pos - TURNING[1]).cross(O.forces.f(i))
    return ' %r %r %r' % (t[0], t[1], t[2])
ids = []
for line in open('initial.txt'):
    if line.startswith('#'): continue
    f = [float(v) for v in line.split()]
    b = O.bodies.append(utils.sphere(Vector3(f[1], f[2], f[3]), f[10], material=MATS[int(f[11])]))
    # Leapfrog start: v_{-1/2} = v0 - dt/2 a0, with a0 = g (no contact at t = 0).
    O.bodies[b].state.vel = Vector3(f[4], f[5], f[6]) - 0.5 * DT * G
    O.bodies[b].state.angVel = Vector3(f[7], f[8], f[9])
    ids.append(b)

frames = open('frames.txt', 'w')
thermo = open('thermo.txt', 'w')
def export():
    # Between InteractionLoop and NewtonIntegrator of step n: pos = x_n, vel = v_{n-1/2},
    # forces and contacts at x_n. On-step velocities: v_n = v_{n-1/2} + dt/2 a_n.
    n = O.iter
    frame = n % FRAME == 0
    ke = rke = 0.0
    rows = []
    for k, b in enumerate(ids):
        s = O.bodies[b].state
        v = s.vel + 0.5 * DT * (O.forces.f(b) / s.mass + G)
        w = s.angVel + 0.5 * DT * O.forces.t(b) / s.inertia[0]
        ke += 0.5 * s.mass * v.dot(v)
        rke += 0.5 * s.inertia[0] * w.dot(w)
        if frame:
            rows.append('%d %r %r %r %r %r %r %r %r %r %r' % (k, s.pos[0], s.pos[1], s.pos[2], v[0], v[1], v[2], w[0], w[1], w[2], O.bodies[b].shape.radius))
    thermo.write('%d %r %r%s\n' % (n, ke, rke, torque()))
    if frame:
        frames.write('frame %d %d\n' % (n, len(rows)))
        frames.write('\n'.join(rows) + '\n')
        pairs = sorted((min(i.id1, i.id2) - NW, max(i.id1, i.id2) - NW) for i in O.interactions
                       if i.isReal and i.id1 >= NW and i.id2 >= NW and i.geom.penetrationDepth > 0)
        frames.write('pairs %d %d\n' % (n, len(pairs)))
        for a, b in pairs:
            frames.write('%d %d\n' % (a, b))

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb(), Bo1_Facet_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom(), Ig2_Facet_Sphere_ScGeom()], [IP2], [LAW2]),
    PyRunner(command='export()', iterPeriod=DUMP, initRun=True),
    RotationEngine(ids=list(range(0, 2)), rotationAxis=Vector3(0.00000000000000000e0, 0.00000000000000000e0, 1.00000000000000000e0), angularVelocity=2.00000000000000000e1, rotateAroundZero=True, zeroPoint=Vector3(0.00000000000000000e0, 0.00000000000000000e0, 0.00000000000000000e0)),
    NewtonIntegrator(damping=0.0, gravity=G),
]
O.dt = DT
start = time.time()
# One step more, so that the export of step STEPS (before its integration) happens.
O.run(STEPS + 1, True)
elapsed = time.time() - start
frames.close()
thermo.close()
open('timing.txt', 'w').write('%r\n' % elapsed)
