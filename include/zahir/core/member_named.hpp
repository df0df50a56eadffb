#pragma once
// Whether a class has a member of a given name, of any kind (function, function template, overload set, data
// member, type). The named concept checks use it to tell a hook that is missing (fine: hooks are optional) from a
// hook that is there with the wrong signature (a compile error that names the expected one), where a plain
// `requires { t.hook(args...); }` would silently skip both.
//
// How: a probe derives from T and from a base with a data member of that name; naming the member through the
// probe is ambiguous exactly when T has one too, and an ambiguous name is a substitution failure.

#include <type_traits>

/// Defines `zahir::detail::member_named_NAME<T>`, true when the class T has a member called NAME.
#define ZAHIR_DEFINE_MEMBER_NAMED(NAME)                                                    \
    namespace zahir::detail {                                                              \
    struct member_named_fallback_##NAME {                                                  \
        int NAME;                                                                          \
    };                                                                                     \
    template <class T>                                                                     \
    struct member_named_probe_##NAME : T, member_named_fallback_##NAME {};                 \
    template <class T>                                                                     \
    concept member_named_##NAME = std::is_class_v<T> && !std::is_final_v<T> && !requires { \
        &member_named_probe_##NAME<T>::NAME;                                               \
    };                                                                                     \
    }
