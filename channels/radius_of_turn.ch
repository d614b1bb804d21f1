# Radius of turn at the reference antenna and at any point of the body, exact at every instant
# and in both turn directions (rigid planar motion, DOMAIN: R_P = |v_P| / |r|). Replaces the
# approximated app-note channels of racelogic_radius_of_turn.ch.
dialect standard

const dx[m] = 3.8
  description: point of interest forward of the reference antenna (negative behind it)
const dy[m] = 1.2
  description: point of interest left of the reference antenna (negative to the right)

channel radius_ref[m] = radius_of_turn(velocity, YawRate)
  description: signed radius of turn at the reference antenna, V/r with exact unit conversions;
  description: ISO 8855 sign (+ left turn, - right turn), NaN when driving straight.
  description: Use it instead of radius_b; abs(radius_ref) for the plain radius
  convention: iso8855
channel radius_poi[m] = radius_at_point(velocity, YawRate, angle_diff(True_Head, heading), dx, dy)
  description: signed radius of turn at the point dx forward, dy left of the antenna, from the
  description: vector form with the sideslip True_Head - heading at the antenna; ISO sign like
  description: radius_ref. Use it instead of radius_a: right in both turn directions, no constants
  description: to approximate and no sign edits (set dx, dy with --const dx=... --const dy=...)
  convention: iso8855
