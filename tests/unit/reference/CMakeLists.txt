# tests/unit/reference: the figure-8 geometry and trailer, and the CSV reader/writer.
furrow_add_test(figure8_reference_test
  SOURCES figure8_reference_test.cpp
  LIBRARIES Furrow::reference)
furrow_add_test(csv_reference_test
  SOURCES csv_reference_test.cpp
  LIBRARIES Furrow::reference)
furrow_add_test(field_rows_reference_test
  SOURCES field_rows_reference_test.cpp
  LIBRARIES Furrow::reference)
