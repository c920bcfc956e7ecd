# compare: the Loop-vs-spline harness (OpenSubdiv + Embree); built when both are enabled.
