//! Consistency of each function: the fixed signature, the output sparsity
//! and every instruction's operands.

use std::collections::HashSet;

use super::error::IrError;
use super::schema::{Dims, FunctionIr, FunctionOutput, Instruction};
use super::signature::{Signature, SIGNATURES};

/// Checks that `functions` are the fourteen of [`SIGNATURES`], in order,
/// each one consistent.
pub(crate) fn check_functions(functions: &[FunctionIr], dims: &Dims) -> Result<(), IrError> {
    if functions.len() != SIGNATURES.len() {
        let expected: Vec<&str> = SIGNATURES.iter().map(|s| s.name).collect();
        let found: Vec<&str> = functions.iter().map(|f| f.name.as_str()).collect();
        return Err(IrError::invalid("functions", format!("the functions [{}]", expected.join(", ")), format!("[{}]", found.join(", "))));
    }
    for (i, (function, signature)) in functions.iter().zip(SIGNATURES).enumerate() {
        let field = format!("functions[{i}]");
        if function.name != signature.name {
            return Err(IrError::invalid(format!("{field}.name"), format!("`{}`", signature.name), format!("`{}`", function.name)));
        }
        check_signature(&field, function, signature, dims)?;
        for (j, output) in function.outputs.iter().enumerate() {
            check_sparsity(&format!("{field}.outputs[{j}]"), output)?;
        }
        check_instructions(&field, function)?;
    }
    Ok(())
}

fn check_signature(field: &str, function: &FunctionIr, signature: &Signature, dims: &Dims) -> Result<(), IrError> {
    let name = signature.name;
    let expected: Vec<&str> = signature.inputs.iter().map(|(n, _)| *n).collect();
    let found: Vec<&str> = function.inputs.iter().map(|i| i.name.as_str()).collect();
    if expected != found {
        return Err(IrError::invalid(format!("{field}.inputs"), format!("`{name}` inputs [{}]", expected.join(", ")), format!("[{}]", found.join(", "))));
    }
    for (k, (input, (_, size))) in function.inputs.iter().zip(signature.inputs).enumerate() {
        check_size(&format!("{field}.inputs[{k}].size"), input.size, size.resolve(dims))?;
    }
    let expected: Vec<&str> = signature.outputs.iter().map(|(n, _, _)| *n).collect();
    let found: Vec<&str> = function.outputs.iter().map(|o| o.name.as_str()).collect();
    if expected != found {
        return Err(IrError::invalid(format!("{field}.outputs"), format!("`{name}` outputs [{}]", expected.join(", ")), format!("[{}]", found.join(", "))));
    }
    for (k, (output, (_, rows, cols))) in function.outputs.iter().zip(signature.outputs).enumerate() {
        check_size(&format!("{field}.outputs[{k}].rows"), output.rows, rows.resolve(dims))?;
        check_size(&format!("{field}.outputs[{k}].cols"), output.cols, cols.resolve(dims))?;
    }
    Ok(())
}

/// A size equal to the model's dimension.
fn check_size(field: &str, found: usize, expected: usize) -> Result<(), IrError> {
    if found == expected {
        Ok(())
    } else {
        Err(IrError::invalid(field, expected.to_string(), found.to_string()))
    }
}

/// CasADi compressed-column sparsity: `cols + 1` non-decreasing column
/// pointers from 0 to the number of nonzeros, rows in range and strictly
/// increasing within each column.
fn check_sparsity(field: &str, output: &FunctionOutput) -> Result<(), IrError> {
    if output.rows.checked_mul(output.cols).is_none() {
        return Err(IrError::invalid(field, "rows * cols that fits in memory", format!("{} x {}", output.rows, output.cols)));
    }
    let colind = &output.colind;
    if Some(colind.len()) != output.cols.checked_add(1) {
        return Err(IrError::invalid(format!("{field}.colind"), format!("{} entries (cols + 1)", output.cols as u128 + 1), format!("{} entries", colind.len())));
    }
    if colind.first() != Some(&0) || colind.last() != Some(&output.row.len()) {
        return Err(IrError::invalid(
            format!("{field}.colind"),
            format!("pointers from 0 to the number of nonzeros ({})", output.row.len()),
            format!("{:?} .. {:?}", colind.first(), colind.last()),
        ));
    }
    for (j, pair) in colind.windows(2).enumerate() {
        if pair[0] > pair[1] {
            return Err(IrError::invalid(format!("{field}.colind[{}]", j + 1), format!("a pointer >= {}", pair[0]), pair[1].to_string()));
        }
        if pair[1] > output.row.len() {
            return Err(IrError::invalid(
                format!("{field}.colind[{}]", j + 1),
                format!("a pointer <= the number of nonzeros ({})", output.row.len()),
                pair[1].to_string(),
            ));
        }
        let rows = &output.row[pair[0]..pair[1]];
        for (k, &row) in rows.iter().enumerate() {
            let at = format!("{field}.row[{}]", pair[0] + k);
            if row >= output.rows {
                return Err(IrError::invalid(at, format!("a row index < {}", output.rows), row.to_string()));
            }
            if k > 0 && row <= rows[k - 1] {
                return Err(IrError::invalid(at, format!("a row index > {} (sorted within column {j})", rows[k - 1]), row.to_string()));
            }
        }
    }
    Ok(())
}

/// Every operand in range, no work slot read before it is written, every
/// output nonzero written exactly once.
fn check_instructions(field: &str, function: &FunctionIr) -> Result<(), IrError> {
    let mut written = HashSet::new();
    let mut outputs: Vec<Vec<bool>> = function.outputs.iter().map(|o| vec![false; o.row.len()]).collect();
    let work = function.work_size;
    for (k, instruction) in function.instructions.iter().enumerate() {
        let at = format!("{field}.instructions[{k}]");
        let slot = |w: usize, what: &str| -> Result<(), IrError> {
            if w >= work {
                Err(IrError::invalid(&at, format!("{what} work index < work_size {work}"), w.to_string()))
            } else {
                Ok(())
            }
        };
        let read = |w: usize| -> Result<(), IrError> {
            slot(w, "an argument")?;
            if written.contains(&w) {
                Ok(())
            } else {
                Err(IrError::invalid(&at, "arguments written by earlier instructions", format!("work slot {w} read before it is written")))
            }
        };
        let out = match *instruction {
            Instruction::Input { out, input, nonzero } => {
                let Some(declared) = function.inputs.get(input) else {
                    return Err(IrError::invalid(&at, format!("an input index < {}", function.inputs.len()), input.to_string()));
                };
                if nonzero >= declared.size {
                    return Err(IrError::invalid(&at, format!("a nonzero < {} of input `{}`", declared.size, declared.name), nonzero.to_string()));
                }
                Some(out)
            }
            Instruction::Output { arg, output, nonzero } => {
                read(arg)?;
                let Some(flags) = outputs.get_mut(output) else {
                    return Err(IrError::invalid(&at, format!("an output index < {}", function.outputs.len()), output.to_string()));
                };
                let name = &function.outputs[output].name;
                match flags.get_mut(nonzero) {
                    None => return Err(IrError::invalid(&at, format!("a nonzero < {} of output `{name}`", flags.len()), nonzero.to_string())),
                    Some(true) => return Err(IrError::invalid(&at, format!("one write of output `{name}` nonzero {nonzero}"), "a second write")),
                    Some(flag) => *flag = true,
                }
                None
            }
            Instruction::Const { out, .. } => Some(out),
            Instruction::Unary { out, arg, .. } => {
                read(arg)?;
                Some(out)
            }
            Instruction::Binary { out, lhs, rhs, .. } => {
                read(lhs)?;
                read(rhs)?;
                Some(out)
            }
        };
        if let Some(out) = out {
            slot(out, "a result")?;
            written.insert(out);
        }
    }
    for (j, flags) in outputs.iter().enumerate() {
        if let Some(nonzero) = flags.iter().position(|&flag| !flag) {
            return Err(IrError::invalid(
                format!("{field}.outputs[{j}]"),
                format!("an OUTPUT instruction for each of its {} nonzeros", flags.len()),
                format!("nonzero {nonzero} never written"),
            ));
        }
    }
    Ok(())
}
