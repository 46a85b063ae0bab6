/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "Basset.H"
#include "addToRunTimeSelectionTable.H"
#include "IFstream.H"
#include "OFstream.H"
#include "Pstream.H"

namespace Foam
{
namespace forceModels
{
    defineTypeNameAndDebug(Basset, 0);
    addToRunTimeSelectionTable(forceModel, Basset, dictionary);
}
}

namespace
{

// Thesis Appendix D: tail time scales (in units of t_win) and weights
const double tTilde[10] =
    {0.1, 0.3, 1.0, 3.0, 10.0, 40.0, 190.0, 1000.0, 6500.0, 50000.0};
const double aTail[10] =
{
    0.23477481312586, 0.28549576238194, 0.28479416718255, 0.26149775537574,
    0.32056200511938, 0.35354490689146, 0.39635904496921, 0.42253908596514,
    0.48317384225265, 0.63661146557001
};

//- Weight of g_n in the window sum (Eq. 55), n = 0..N
double windowWeight(const int n, const int N)
{
    auto part = [](double k, double s)
    {
        // (k + s 4/3)/((k + s)^1.5 + (k + s 3/2) sqrt(k)), s = +-1
        return (k + s*4.0/3.0)/(std::pow(k + s, 1.5) + (k + s*1.5)*std::sqrt(k));
    };
    if (n == 0)
    {
        return 4.0/3.0;
    }
    if (n == N)
    {
        return part(N, -1);
    }
    return part(n, 1) + part(n, -1);
}

double phi(const double z)
{
    return std::expm1(z)/z;
}

} // namespace


Foam::forceModels::Basset::Basset
(
    const dictionary& coeffs,
    const couplingFields& fields
)
:
    forceModel(coeffs, fields),
    history_()
{
    const Time& runTime = fields.mesh().time();
    const scalar dt = runTime.deltaTValue();
    const scalar tWin = nWindow*dt;
    for (label n = 0; n <= nWindow; ++n)
    {
        windowW_[n] = windowWeight(n, nWindow)*std::sqrt(dt);
    }
    for (label i = 0; i < nTail; ++i)
    {
        const scalar ti = tTilde[i]*tWin;
        const scalar z = dt/(2*ti);
        const scalar c =
            aTail[i]*2*std::sqrt(constant::mathematical::e*ti)*std::exp(-tWin/(2*ti));
        tailGN_[i] = c*(1 - phi(-z));
        tailGN1_[i] = c*std::exp(-z)*(phi(z) - 1);
        tailDecay_[i] = std::exp(-z);
    }
    const fileName file
    (
        runTime.globalPath()/"DEM"/"restart"/("basset." + runTime.timeName())
    );
    if (isFile(file))
    {
        readState(file);
        Info<< "Basset: history of " << history_.size() << " particles from "
            << file << endl;
    }
}


void Foam::forceModels::Basset::advance
(
    List<vector>& h,
    const vector& f,
    const scalar cB
) const
{
    const scalar dt = fields_.mesh().time().deltaTValue();

    // Shift the window: g_k(t) = g_k-1(t - dt), then the new slope
    for (label k = nWindow + 1; k > 0; --k)
    {
        h[slotG + k] = h[slotG + k - 1];
    }
    h[slotG] = (f - h[0])/dt;
    h[0] = f;

    vector Fwin(Zero);
    for (label n = 0; n <= nWindow; ++n)
    {
        Fwin += windowW_[n]*h[slotG + n];
    }

    // Tail terms are kept pre-multiplied by their weight a_i (and over cB)
    const vector& gN = h[slotG + nWindow];
    const vector& gN1 = h[slotG + nWindow + 1];
    vector Ftail(Zero);
    for (label i = 0; i < nTail; ++i)
    {
        vector& Fi = h[slotTail + i];
        Fi = tailGN_[i]*gN + tailGN1_[i]*gN1 + tailDecay_[i]*Fi;
        Ftail += Fi;
    }
    h[slotForce] = cB*(Fwin + Ftail);
}


void Foam::forceModels::Basset::update
(
    const UList<particleSample>& held,
    const label maxTag
)
{
    const volVectorField& lapU = fields_.laplacianU();
    List<vector> fNow(maxTag, Zero);
    List<vector> dNow(maxTag, Zero);
    labelList heldBy(maxTag, Zero);
    for (const particleSample& s : held)
    {
        fNow[s.index] = s.Uf - s.v + sqr(s.d)/24*lapU[s.cell];
        dNow[s.index] = vector(s.d, 0, 0);
        heldBy[s.index] = 1;
    }
    Pstream::listCombineGather(fNow, plusEqOp<vector>());
    Pstream::listCombineScatter(fNow);
    Pstream::listCombineGather(dNow, plusEqOp<vector>());
    Pstream::listCombineScatter(dNow);
    Pstream::listCombineGather(heldBy, plusEqOp<label>());
    Pstream::listCombineScatter(heldBy);

    // Gone particles leave their history behind
    labelList gone;
    forAllConstIters(history_, iter)
    {
        const label i = iter.key();
        if (i >= maxTag || heldBy[i] == 0)
        {
            gone.append(i);
        }
    }
    history_.erase(gone);

    const scalar base =
        1.5*std::sqrt(constant::mathematical::pi*fields_.rhoF()*fields_.muF());
    for (label i = 0; i < maxTag; ++i)
    {
        if (heldBy[i] == 0)
        {
            continue;
        }
        const vector f = fNow[i]/heldBy[i];
        const scalar d = dNow[i].x()/heldBy[i];
        auto iter = history_.find(i);
        if (!iter.found())
        {
            // First sight: no slope yet
            List<vector> h(nSlots, Zero);
            h[0] = f;
            history_.insert(i, h);
            iter = history_.find(i);
        }
        advance(iter(), f, base*sqr(d));
    }
}


Foam::vector Foam::forceModels::Basset::force(const particleSample& s) const
{
    const auto iter = history_.cfind(s.index);
    return iter.found() ? iter()[slotForce] : vector::zero;
}


void Foam::forceModels::Basset::writeState
(
    const fileName& dir,
    const word& timeName
) const
{
    if (!Pstream::master())
    {
        return;
    }
    const fileName root
    (
        dir.isAbsolute() ? dir : fields_.mesh().time().globalPath()/dir
    );
    mkDir(root);
    OFstream os(root/("basset." + timeName));
    os.precision(17);
    os  << "// Basset history: atom id, then " << nSlots
        << " vectors (f, g_0..g_N+1, tail integrals, force); dt "
        << fields_.mesh().time().deltaTValue() << nl
        << history_.size() << nl;
    for (const label i : history_.sortedToc())
    {
        os  << i + 1;
        for (const vector& v : history_[i])
        {
            os  << ' ' << v.x() << ' ' << v.y() << ' ' << v.z();
        }
        os  << nl;
    }
}


void Foam::forceModels::Basset::readState(const fileName& file)
{
    IFstream is(file);
    string header;
    is.getLine(header);
    label n = 0;
    is  >> n;
    for (label p = 0; p < n; ++p)
    {
        label tag = 0;
        is  >> tag;
        List<vector> h(nSlots);
        for (vector& v : h)
        {
            is  >> v.x() >> v.y() >> v.z();
        }
        if (!is.good())
        {
            FatalIOErrorInFunction(is)
                << "Basset history " << file << " is cut short at particle "
                << p + 1 << " of " << n << exit(FatalIOError);
        }
        history_.insert(tag - 1, h);
    }
}
