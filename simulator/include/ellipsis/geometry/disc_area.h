// The area of a plane triangle inside a disc, exactly: the pick weight of a triangle the tent
// model cannot describe is its area between two spheroids of a time bin (area_below in
// ellipse_section.h), and in the triangle's plane the inside of a spheroid is a disc after an
// affine map (an ellipse; a circle for the confocal sphere).
#pragma once

namespace ellipsis {

// Area of the triangle (p[0], p[1], p[2]) (2D, either orientation) inside the disc of `radius`
// about the origin. The signed sum over the edges of the area of the disc inside the triangle
// (origin, p_i, p_i+1): each edge is cut where it crosses the circle, its inner pieces add
// triangles and its outer pieces circular sectors. Exact up to rounding; 0 for radius <= 0.
double triangle_disc_area(const double p[3][2], double radius);

}  // namespace ellipsis
