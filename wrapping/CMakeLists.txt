# Python wrapping of TSurfaces. Only used with ITK's wrapping on (ITK_WRAP_PYTHON): ITK's
# wrapping infrastructure adds this directory itself, inside an ITK build (the module in
# Modules/Remote), for an external module against a wrapped ITK build tree, and for a wheel
# (pyproject.toml); with BUILD_TESTING on it adds test/ as well (itk_end_wrap_module). The
# *.wrap files placed next to this file are picked up automatically, one submodule per file
# (named like the header of the class it wraps). docs/python.md lists what is wrapped.
#
# The standalone build cannot run SWIG; instead test/wrapping/ compiles, in C++,
# the template instantiations these .wrap files declare
# (TSurfacesWrappingInstantiationTest) and checks that every public filter header
# has a .wrap file (TSurfacesWrappingCoverageTest).
option(TSurfaces_WRAP_TopologyAdaptiveModel
  "Wrap the TopologyAdaptiveModel engine (its std::function members are not callable from Python)" ON)
mark_as_advanced(TSurfaces_WRAP_TopologyAdaptiveModel)

itk_wrap_module(TSurfaces)

# Classes used by others first: the enumerations (the filters' and the engine's
# SetPropagationMode / SetIntensityModel take them), then the engine
# (TSurfaceImageToMeshFilter::GetModel); the remaining .wrap files follow in alphabetical
# order. The phantom shapes and their image source are test support (test/support/),
# neither installed nor wrapped.
set(WRAPPER_SUBMODULE_ORDER
  itkTSurfacesEnums
  itkTopologyAdaptiveModel
  )
itk_auto_load_submodules()
itk_end_wrap_module()
