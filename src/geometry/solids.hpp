#pragma once
// Solid walls as signed-distance shapes. Each solid belongs to a rigid body that moves
// horizontally (the tank sways, the piston strokes); the shape is given in the body's rest frame
// and displaced by the body's offset. Signed distance is positive in the fluid, negative inside
// the solid; the normal is the unit vector pointing from the solid into the fluid.
// These shapes drive the wall contact condition, the wall-crossing count, and the fluid fill.
#include <array>
#include <string>
#include <vector>

namespace isph {

enum class BodyId : int { tank = 0, piston = 1 };

enum class SolidKind {
  half_plane,  // n . r < c: a tank's bottom or side wall, or a piston's face (one solid per face,
               // so that a particle in a corner meets both)
  polygon,     // a closed polygon (vertices counter-clockwise)
  circle,      // a disc
};

struct Solid {
  SolidKind kind = SolidKind::polygon;
  BodyId body = BodyId::tank;
  std::string name;  // for messages
  double nx = 0.0, ny = 1.0, c = 0.0;  // half plane: unit normal into the fluid, n . r = c on the face
  std::vector<std::array<double, 2>> vertices;
  double cx = 0.0, cy = 0.0, radius = 0.0;
};

struct SignedDistance {
  double d = 0.0;
  double nx = 0.0, ny = 1.0;
};

// Signed distance of (x, y) to `s` displaced horizontally by `offset`.
SignedDistance signed_distance(const Solid& s, double x, double y, double offset = 0.0);

// Polygon helpers (vertices in order; either orientation is accepted and made counter-clockwise).
double polygon_area(const std::vector<std::array<double, 2>>& v);
void make_counter_clockwise(std::vector<std::array<double, 2>>& v);
// Axis-aligned bounding box {xmin, ymin, xmax, ymax} of a polygon or circle solid.
std::array<double, 4> bounding_box(const Solid& s);

// The offset from a point inside the solids to its mirror image across the nearest face of the
// fluid region: twice the way out of every solid it lies in (alternating projections, exact for
// a tank's faces and corners). Zero for a point in the fluid.
std::array<double, 2> mirror_offset(const std::vector<Solid>& solids, double x, double y);

}  // namespace isph

namespace isph {
// The half plane n . r < c (n the unit normal into the fluid), moving with `body`.
Solid make_half_plane(double nx, double ny, double c, BodyId body, std::string name);
// Constructors of the obstacle shapes (fixed to the tank body).
Solid make_rectangle(double x0, double y0, double x1, double y1, std::string name);
Solid make_polygon(std::vector<std::array<double, 2>> vertices, std::string name);
Solid make_circle(double cx, double cy, double radius, std::string name);
}  // namespace isph
