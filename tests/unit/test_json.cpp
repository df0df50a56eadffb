#include <sstream>

#include <doctest/doctest.h>

#include "zahir/io/json.hpp"

TEST_CASE("JsonWriter writes nested objects, escapes strings and refuses NaN") {
    std::ostringstream out;
    zahir::io::JsonWriter json(out);
    json.begin_object();
    json.field("name", "a \"quoted\"\\path\n\x01");
    json.key("list").begin_array().value(1).value(2.5).value(std::nan("")).end_array();
    json.key("empty").begin_array().end_array();
    json.key("inner").begin_object().field("ok", true).field("v", zahir::Vec3(1, -0.5f, 3)).end_object();
    json.end_object();
    CHECK(out.str() ==
          "{\n  \"name\": \"a \\\"quoted\\\"\\\\path\\n\\u0001\",\n  \"list\": [\n    1,\n    2.5,\n    null\n  ],\n"
          "  \"empty\": [],\n  \"inner\": {\n    \"ok\": true,\n    \"v\": [1, -0.5, 3]\n  }\n}\n");
}
