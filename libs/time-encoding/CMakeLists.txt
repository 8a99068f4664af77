# Package "time-encoding": the time line of a stroke's spatial mixture (writing order, direction
# and duration of each component), used by the character pipeline and curved-axis regression.
inklearn_add_library(inklearn_time_encoding)
