//! The CasADi operations the IR may contain, split by arity so that every
//! consumer (the emitter table of lolnmpc-build) matches them exhaustively.

/// Defines an op enum with its IR names (`OP_` prefix dropped).
macro_rules! ops {
    ($(#[$doc:meta])* $enum:ident { $($(#[$vdoc:meta])* $variant:ident = $name:literal,)* }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum $enum {
            $($(#[$vdoc])* $variant,)*
        }

        impl $enum {
            /// Every op of this arity, in declaration order.
            pub const ALL: &'static [$enum] = &[$($enum::$variant,)*];

            /// The op's name in the IR (CasADi's `OP_<name>`).
            pub fn name(self) -> &'static str {
                match self {
                    $($enum::$variant => $name,)*
                }
            }

            /// The op with IR name `name`, if it has this arity.
            pub fn from_name(name: &str) -> Option<Self> {
                match name {
                    $($name => Some($enum::$variant),)*
                    _ => None,
                }
            }
        }
    };
}

ops! {
    /// A one-argument op: `w[o] = OP(w[a])`.
    UnaryOp {
        /// `a`
        Assign = "ASSIGN",
        /// `-a`
        Neg = "NEG",
        /// `exp(a)`
        Exp = "EXP",
        /// `log(a)`
        Log = "LOG",
        /// `sqrt(a)`
        Sqrt = "SQRT",
        /// `a * a`
        Sq = "SQ",
        /// `2 a`
        Twice = "TWICE",
        /// `sin(a)`
        Sin = "SIN",
        /// `cos(a)`
        Cos = "COS",
        /// `tan(a)`
        Tan = "TAN",
        /// `asin(a)`
        Asin = "ASIN",
        /// `acos(a)`
        Acos = "ACOS",
        /// `atan(a)`
        Atan = "ATAN",
        /// `|a|`
        Fabs = "FABS",
        /// `-1, 0 or 1` by the sign of `a` (NaN stays NaN)
        Sign = "SIGN",
        /// `1 / a`
        Inv = "INV",
        /// `sinh(a)`
        Sinh = "SINH",
        /// `cosh(a)`
        Cosh = "COSH",
        /// `tanh(a)`
        Tanh = "TANH",
        /// `1` if `a == 0`, else `0`
        Not = "NOT",
        /// `floor(a)`
        Floor = "FLOOR",
        /// `ceil(a)`
        Ceil = "CEIL",
        /// `log(1 + a)`
        Log1p = "LOG1P",
        /// `exp(a) - 1`
        Expm1 = "EXPM1",
    }
}

ops! {
    /// A two-argument op: `w[o] = OP(w[a], w[b])`.
    BinaryOp {
        /// `a + b`
        Add = "ADD",
        /// `a - b`
        Sub = "SUB",
        /// `a * b`
        Mul = "MUL",
        /// `a / b`
        Div = "DIV",
        /// `a ^ b`
        Pow = "POW",
        /// `a ^ b` with `b` a constant
        ConstPow = "CONSTPOW",
        /// `atan2(a, b)`
        Atan2 = "ATAN2",
        /// `|a|` with the sign of `b`
        Copysign = "COPYSIGN",
        /// `fmin(a, b)`
        Fmin = "FMIN",
        /// `fmax(a, b)`
        Fmax = "FMAX",
        /// `1` if `a < b`, else `0`
        Lt = "LT",
        /// `1` if `a <= b`, else `0`
        Le = "LE",
        /// `1` if `a == b`, else `0`
        Eq = "EQ",
        /// `1` if `a != b`, else `0`
        Ne = "NE",
        /// `1` if `a != 0` and `b != 0`, else `0`
        And = "AND",
        /// `1` if `a != 0` or `b != 0`, else `0`
        Or = "OR",
        /// `b` if `a != 0`, else `0`
        IfElseZero = "IF_ELSE_ZERO",
        /// `fmod(a, b)`
        Fmod = "FMOD",
        /// `sqrt(a^2 + b^2)`
        Hypot = "HYPOT",
    }
}
