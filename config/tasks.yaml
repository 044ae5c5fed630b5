# LTL tasks of Sec. VII-A over the propositions of config/environments/*.yaml.
# phi_1 is eq. (16) with the parentheses the text intends: the printed formula
#   (F b & FG y & G !r) | (F r & FG y & G !b) & G !o
# would bind "& G !o" to the second disjunct only (& binds tighter than |); the task reads
# "reach either the blue or the red region ... while avoiding dangerous obstacle regions" for both.
phi1: "((F blue & F G yellow & G !red) | (F red & F G yellow & G !blue)) & G !obs"
# phi_2 is eq. (17).
phi2: "F blue & F red & F G yellow & G !obs"
