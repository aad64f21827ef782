# XML_DOCUMENTATION would generate Qt help files, which need Qt development packages; the
# <Documentation> elements still reach the GUI's property tooltips and panels.
paraview_add_plugin(StrainMorphPlugin
  VERSION "${PROJECT_VERSION}"
  MODULES StrainMorph::Filters
  SERVER_MANAGER_XML StrainMorph.xml
  XML_DOCUMENTATION OFF)
