# scripts/bench-render-cycles.py — Blender Cycles (CPU) side of scripts/bench-render (d): renders
# the OBJ of the exact frame mobrender renders, with the same camera, size, samples, path length
# and threads, no adaptive sampling, no denoising, transparent film; lights like the Embree
# tutorial run beside it (uniform 0.9 sky + a small sun). The OBJ is Y-up; Blender's importer
# turns it Z-up, (x, y, z) -> (x, -z, y), and the camera and sun are turned the same way.
#   usage: blender -b --factory-startup -P scripts/bench-render-cycles.py -- OBJ OUT.png W H SPP DEPTH THREADS
#          EX EY EZ TX TY TZ FOV_DEG
import math
import sys

import bpy
from mathutils import Vector

args = sys.argv[sys.argv.index("--") + 1:]
obj, out = args[0], args[1]
w, h, spp, depth, threads = (int(a) for a in args[2:7])
def z_up(v):
    return Vector((v[0], -v[2], v[1]))


eye = z_up([float(a) for a in args[7:10]])
target = z_up([float(a) for a in args[10:13]])
fov = math.radians(float(args[13]))

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.wm.obj_import(filepath=obj)  # default axes: file -Z forward, +Y up
scene = bpy.context.scene

cam_data = bpy.data.cameras.new("cam")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle = fov
cam = bpy.data.objects.new("cam", cam_data)
scene.collection.objects.link(cam)
cam.location = eye
cam.rotation_mode = "QUATERNION"
cam.rotation_quaternion = (target - eye).to_track_quat("-Z", "Y")  # look at the target, world Z up
scene.camera = cam

world = bpy.data.worlds.new("world")
world.use_nodes = True
bg = world.node_tree.nodes["Background"]
bg.inputs[0].default_value = (0.9, 0.9, 0.9, 1.0)
bg.inputs[1].default_value = 1.0
scene.world = world

sun_data = bpy.data.lights.new("sun", type="SUN")
sun_data.energy = 2.2
sun_data.angle = 0.16
sun = bpy.data.objects.new("sun", sun_data)
scene.collection.objects.link(sun)
to_light = z_up((-0.26, 0.79, 0.56)).normalized()
sun.rotation_mode = "QUATERNION"
sun.rotation_quaternion = (-to_light).to_track_quat("-Z", "Y")  # a sun shines along its -Z

scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = spp
scene.cycles.use_adaptive_sampling = False
scene.cycles.use_denoising = False
scene.cycles.max_bounces = depth
scene.render.threads_mode = "FIXED"
scene.render.threads = threads
scene.render.resolution_x, scene.render.resolution_y = w, h
scene.render.resolution_percentage = 100
scene.render.film_transparent = True
scene.render.image_settings.file_format = "PNG"
scene.render.filepath = out
bpy.ops.render.render(write_still=True)
