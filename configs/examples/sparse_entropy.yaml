# The sparse_entropy utility with every parameter at its default
# (plugins/utilities/sparse_entropy/README.md). Goal selectors refer to it by its name here.
utilities:
  entropy:
    type: sparse_entropy
    horizontal_rays: 36
    vertical_rays: 10
    range_m: null      # the sensor's range
    window_deg: null   # the sensor's horizontal field of view
