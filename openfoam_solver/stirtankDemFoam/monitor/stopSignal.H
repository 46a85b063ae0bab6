/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::stopSignal

Description
    The checkpoint-and-stop signal (the stopAtWriteNowSignal optimisation
    switch, SIGUSR1 from the Python runner), decided by all ranks together
    at one point of each step.

    Why not OpenFOAM's own handler: it calls Time::stopAt(saWriteNow), which
    sets the end time to GREAT until the next ++runTime agrees on a stop. mpirun
    passes the signal to each rank at its own moment, so a rank whose handler
    ran after that agreement had its end time put back to GREAT, ran on alone,
    and waited in a collective the others had left: an np-2 run that never
    stopped after the signal (the slow resume test, once). Here the handler
    only raises a flag (from whatever thread the signal lands on); the ranks
    take the flag's maximum at the end of each step, so they stop at the same
    step, all with a checkpoint. A rank's signal that comes after the stop is
    ignored, through MPI's finalise too.

\*---------------------------------------------------------------------------*/

#ifndef stopSignal_H
#define stopSignal_H

#include "sigStopAtWriteNow.H"
#include "PstreamReduceOps.H"

#include <csignal>

namespace Foam
{

class stopSignal
{
    //- The signal (<= 0: none asked for)
    const int signal_;

    static volatile std::sig_atomic_t& raised()
    {
        static volatile std::sig_atomic_t flag = 0;
        return flag;
    }

    static void handler(int)
    {
        raised() = 1;
    }

public:

    //- Reads the switch's signal (argList has set it); construct it before
    //  the Time, so that it outlives the Time (see the destructor)
    stopSignal()
    :
        signal_(sigStopAtWriteNow::signalNumber())
    {}

    //- Take over the signal from OpenFOAM's handler, which the Time
    //  installed: call once the Time exists
    void takeOver() const
    {
        if (signal_ > 0)
        {
            struct sigaction action = {};
            action.sa_handler = handler;
            sigemptyset(&action.sa_mask);
            action.sa_flags = SA_RESTART;
            if (sigaction(signal_, &action, nullptr) != 0)
            {
                FatalErrorInFunction
                    << "cannot handle signal " << signal_ << exit(FatalError);
            }
        }
    }

    //- After the Time is gone, a late signal is ignored. Why: the Time's
    //  destructor puts back the handler OpenFOAM saved, which acts on the
    //  destroyed Time; a rank whose signal came after the stop crashed in
    //  MPI's finalise (or hung there), failing a run whose checkpoint was
    //  written
    ~stopSignal()
    {
        if (signal_ > 0)
        {
            std::signal(signal_, SIG_IGN);
        }
    }

    //- Has any rank been sent the signal? Collective: every rank asks at
    //  the same point of every step
    bool agreed() const
    {
        if (signal_ <= 0)
        {
            return false;
        }
        label any = raised();
        reduce(any, maxOp<label>());
        return any > 0;
    }

    int signal() const
    {
        return signal_;
    }
};

} // namespace Foam

#endif
