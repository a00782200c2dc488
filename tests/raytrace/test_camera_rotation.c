/* rt_camera_rotation gives anim the rotation of the camera that renders a frame, in the
 * convention of the game's query.camera_rotation: the direction (−sin y cos p, −sin p,
 * cos y cos p) of pitch p and yaw y is the camera's forward, for turntable orbits (every
 * frame of a revolution, at several elevations) and for explicit position/target cameras,
 * and it does not depend on the bounds the camera frames. */
#include <stdio.h>

#include "check.h"
#include "rt_fixture.h"

#define DEG (3.14159265358979f / 180.0f)

static void check_cam(const char *what, const scn_camera *desc, int frame) {
  float rot[2];
  rt_camera_rotation(desc, frame, rot);
  const float lo[3] = {-3, 0, 2}, hi[3] = {-1, 4, 5}; /* bounds unlike rt_camera_rotation's */
  rt_camera c;
  rt_camera_setup(desc, frame, lo, hi, 16.0f / 9.0f, &c);
  float p = rot[0] * DEG, y = rot[1] * DEG;
  float d[3] = {-sinf(y) * cosf(p), -sinf(p), cosf(y) * cosf(p)};
  for (int k = 0; k < 3; k++)
    CHECK_MSG(fabsf(d[k] - c.forward[k]) < 1e-5f, "%s frame %d: rotation (%g, %g) looks along %g not %g (axis %d)",
              what, frame, rot[0], rot[1], d[k], c.forward[k], k);
}

int main(void) {
  scn_camera t;
  memset(&t, 0, sizeof t);
  t.auto_frame = true, t.turntable = true, t.turntable_frames = 12, t.fov_deg = 30, t.margin = 0.08f;
  const float elevations[] = {0, 20, 45, -30};
  for (int e = 0; e < 4; e++) {
    t.elevation_deg = elevations[e], t.azimuth_deg = 35;
    for (int f = 0; f < 12; f++) check_cam("turntable", &t, f);
  }
  /* the default view (azimuth 35°, elevation 20°) looks down by 20°, toward −Z and −X */
  t.elevation_deg = 20;
  float rot[2];
  rt_camera_rotation(&t, 0, rot);
  CHECK_NEAR(rot[0], 20.0, 1e-4);
  CHECK_NEAR(rot[1], 180.0 - 35.0, 1e-4); /* looking toward −Z is yaw 180; the orbit's +X side turns it */
  scn_camera x;
  memset(&x, 0, sizeof x);
  x.auto_frame = false, x.fov_deg = 30;
  x.position[0] = 4, x.position[1] = 3, x.position[2] = -2;
  x.target[0] = 0, x.target[1] = 1, x.target[2] = 0;
  check_cam("position/target", &x, 0);
  check_cam("position/target", &x, 7);
  return check_summary("raytrace.camera_rotation");
}
