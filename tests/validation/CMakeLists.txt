# Tests of the validation library's measures: all `unit`. Labelled `measures`, since `validation`
# is the label of the long runs.
wcsph_module_tests(validation LIBRARIES validation LABEL measures)
