# Racelogic application note "Calculating Radius of Turn from Yaw Rate": its three VBOX Tools
# maths channels, verbatim, so results can be compared with what VBOX Tools shows.
# They assume a CLOCKWISE (right-hand) run; for anything else use radius_of_turn.ch.
dialect vbox

const dx[m] = 3.8
  description: point of interest forward of the reference antenna (always positive)
const dy[m] = 1.2
  description: point of interest left of the reference antenna (negative to the right)
const c[m] = 3.99
  description: distance from the reference antenna to the point of interest, sqrt(dx^2 + dy^2);
  description: the app note writes it as the number 3.99 in radius_a

# The app note's letter codes, mapped to the channel names of a VBOX log.
alias YK = True_Head
alias D = heading
alias C = velocity
alias YQ = YawRate
alias YY = radius_b
alias YX = angle_A

channel angle_A[deg] = 90-(YK-D)+ARCTAN(dy/dx)
  description: angle A of the app note between radius b and the line antenna-to-point, degrees;
  description: spikes by 360 where True_Head and heading straddle north (cos hides it)
channel radius_b[m] = ((C*0.2777)/(YQ*0.0174))
  description: radius of turn at the reference antenna, speed over yaw rate with the app note's
  description: 0.2777 and 0.0174 (0.28 % too large); negative on an anticlockwise run.
  description: Use it only to reproduce VBOX Tools; radius_ref in radius_of_turn.ch is exact
channel radius_a[m] = SQRT((c^2)+(YY^2)-2*c*YY*cos(YX))
  description: radius of turn at the point dx, dy by the cosine rule (the app note's 3.99 is the
  description: constant c); 0.28 % too large like radius_b. Clockwise runs only as published: the
  description: app note's anticlockwise edit (swap the headings, invert b) also needs dy negated.
  description: Use radius_poi in radius_of_turn.ch, exact in both directions
