# Billion laughs: each level multiplies by 9; expanded it would be 9^9 scalars.
name: Test IMU
source: "test"
accelerometer:
  bias: &a ["1 mg","1 mg","1 mg","1 mg","1 mg","1 mg","1 mg","1 mg","1 mg"]
  noise: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a]
  scale_factor: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b]
  cross_axis: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c]
gyroscope:
  bias: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d]
  noise: &f [*e,*e,*e,*e,*e,*e,*e,*e,*e]
  scale_factor: &g [*f,*f,*f,*f,*f,*f,*f,*f,*f]
  cross_axis: &h [*g,*g,*g,*g,*g,*g,*g,*g,*g]
  g_sensitivity: [*h,*h,*h,*h,*h,*h,*h,*h,*h]
