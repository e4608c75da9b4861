//! Typed `ApplicationReturnStatus`, with an arm for values 3.11 does not know.

use ipopt_sys as sys;

/// How an Ipopt solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Status {
    SolveSucceeded,
    SolvedToAcceptableLevel,
    InfeasibleProblemDetected,
    SearchDirectionBecomesTooSmall,
    DivergingIterates,
    UserRequestedStop,
    FeasiblePointFound,
    MaximumIterationsExceeded,
    RestorationFailed,
    ErrorInStepComputation,
    MaximumCpuTimeExceeded,
    NotEnoughDegreesOfFreedom,
    InvalidProblemDefinition,
    InvalidOption,
    InvalidNumberDetected,
    UnrecoverableException,
    NonIpoptExceptionThrown,
    InsufficientMemory,
    InternalError,
    /// A code the 3.11 headers do not define.
    Unknown(i32),
}

impl Status {
    pub fn from_code(code: i32) -> Self {
        use Status::*;
        match code {
            sys::ApplicationReturnStatus_Solve_Succeeded => SolveSucceeded,
            sys::ApplicationReturnStatus_Solved_To_Acceptable_Level => SolvedToAcceptableLevel,
            sys::ApplicationReturnStatus_Infeasible_Problem_Detected => InfeasibleProblemDetected,
            sys::ApplicationReturnStatus_Search_Direction_Becomes_Too_Small => {
                SearchDirectionBecomesTooSmall
            }
            sys::ApplicationReturnStatus_Diverging_Iterates => DivergingIterates,
            sys::ApplicationReturnStatus_User_Requested_Stop => UserRequestedStop,
            sys::ApplicationReturnStatus_Feasible_Point_Found => FeasiblePointFound,
            sys::ApplicationReturnStatus_Maximum_Iterations_Exceeded => MaximumIterationsExceeded,
            sys::ApplicationReturnStatus_Restoration_Failed => RestorationFailed,
            sys::ApplicationReturnStatus_Error_In_Step_Computation => ErrorInStepComputation,
            sys::ApplicationReturnStatus_Maximum_CpuTime_Exceeded => MaximumCpuTimeExceeded,
            sys::ApplicationReturnStatus_Not_Enough_Degrees_Of_Freedom => NotEnoughDegreesOfFreedom,
            sys::ApplicationReturnStatus_Invalid_Problem_Definition => InvalidProblemDefinition,
            sys::ApplicationReturnStatus_Invalid_Option => InvalidOption,
            sys::ApplicationReturnStatus_Invalid_Number_Detected => InvalidNumberDetected,
            sys::ApplicationReturnStatus_Unrecoverable_Exception => UnrecoverableException,
            sys::ApplicationReturnStatus_NonIpopt_Exception_Thrown => NonIpoptExceptionThrown,
            sys::ApplicationReturnStatus_Insufficient_Memory => InsufficientMemory,
            sys::ApplicationReturnStatus_Internal_Error => InternalError,
            other => Unknown(other),
        }
    }

    /// Ipopt's `ApplicationReturnStatus` code (the inverse of [`Status::from_code`]).
    pub fn code(self) -> i32 {
        use Status::*;
        match self {
            SolveSucceeded => sys::ApplicationReturnStatus_Solve_Succeeded,
            SolvedToAcceptableLevel => sys::ApplicationReturnStatus_Solved_To_Acceptable_Level,
            InfeasibleProblemDetected => sys::ApplicationReturnStatus_Infeasible_Problem_Detected,
            SearchDirectionBecomesTooSmall => {
                sys::ApplicationReturnStatus_Search_Direction_Becomes_Too_Small
            }
            DivergingIterates => sys::ApplicationReturnStatus_Diverging_Iterates,
            UserRequestedStop => sys::ApplicationReturnStatus_User_Requested_Stop,
            FeasiblePointFound => sys::ApplicationReturnStatus_Feasible_Point_Found,
            MaximumIterationsExceeded => sys::ApplicationReturnStatus_Maximum_Iterations_Exceeded,
            RestorationFailed => sys::ApplicationReturnStatus_Restoration_Failed,
            ErrorInStepComputation => sys::ApplicationReturnStatus_Error_In_Step_Computation,
            MaximumCpuTimeExceeded => sys::ApplicationReturnStatus_Maximum_CpuTime_Exceeded,
            NotEnoughDegreesOfFreedom => sys::ApplicationReturnStatus_Not_Enough_Degrees_Of_Freedom,
            InvalidProblemDefinition => sys::ApplicationReturnStatus_Invalid_Problem_Definition,
            InvalidOption => sys::ApplicationReturnStatus_Invalid_Option,
            InvalidNumberDetected => sys::ApplicationReturnStatus_Invalid_Number_Detected,
            UnrecoverableException => sys::ApplicationReturnStatus_Unrecoverable_Exception,
            NonIpoptExceptionThrown => sys::ApplicationReturnStatus_NonIpopt_Exception_Thrown,
            InsufficientMemory => sys::ApplicationReturnStatus_Insufficient_Memory,
            InternalError => sys::ApplicationReturnStatus_Internal_Error,
            Unknown(code) => code,
        }
    }

    /// True when the returned point is an optimum (to the requested or the
    /// acceptable tolerance), or a feasible point of a square problem.
    pub fn is_success(self) -> bool {
        matches!(
            self,
            Status::SolveSucceeded | Status::SolvedToAcceptableLevel | Status::FeasiblePointFound
        )
    }

    /// True when the algorithm ran and stopped normally, so the application's
    /// internal structures are valid for a `ReOptimizeTNLP` afterwards.
    pub(crate) fn algorithm_ran(self) -> bool {
        use Status::*;
        matches!(
            self,
            SolveSucceeded
                | SolvedToAcceptableLevel
                | InfeasibleProblemDetected
                | SearchDirectionBecomesTooSmall
                | DivergingIterates
                | UserRequestedStop
                | FeasiblePointFound
                | MaximumIterationsExceeded
                | RestorationFailed
                | MaximumCpuTimeExceeded
        )
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Unknown(code) => write!(f, "unknown Ipopt status {code}"),
            other => write!(f, "{other:?}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_code_round_trips_and_unknown_is_kept() {
        for code in [
            0, 1, 2, 3, 4, 5, 6, -1, -2, -3, -4, -10, -11, -12, -13, -100, -101, -102, -199,
        ] {
            let status = Status::from_code(code);
            assert!(!matches!(status, Status::Unknown(_)), "{code}");
            assert_eq!(status.code(), code);
        }
        assert_eq!(Status::from_code(42), Status::Unknown(42));
        assert_eq!(Status::Unknown(42).code(), 42);
        assert!(Status::SolveSucceeded.is_success());
        assert!(!Status::InfeasibleProblemDetected.is_success());
    }
}
