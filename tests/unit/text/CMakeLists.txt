# tests/unit/text: numbers and quoted strings as each format they go into writes them.
furrow_add_test(text_format_test SOURCES text_format_test.cpp LIBRARIES Furrow::text TIMEOUT 60)
