# Python wrapping of TSurfaces. Only used inside an ITK build with wrapping on
# (ITK_WRAP_PYTHON): ITK's wrapping infrastructure adds this directory itself.
# The *.wrap files placed next to this file are picked up automatically.
itk_wrap_module(TSurfaces)
itk_auto_load_submodules()
itk_end_wrap_module()
